// The FileStorage subset reader and writer on their own: syntax, types, line numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stereo/file_storage.h"
#include "stereo_test_util.h"

namespace st {
namespace {

using test::expectFormatError;

// What OpenCV 4.6 writes (cv::FileStorage, YAML), verbatim.
constexpr const char* kOpenCvYaml = R"(%YAML:1.0
---
s: hello world
n: 5
r: 1.0000000000000001e-01
nan: .Nan
inf: .Inf
m: !!opencv-matrix
   rows: 2
   cols: 2
   dt: f
   data: [ 1.50000000e+00, 2., 3., 4. ]
v: !!opencv-matrix
   rows: 3
   cols: 1
   dt: i
   data: [ 1, 2, 3 ]
images:
  - left01.jpg
  - "right 01.jpg"
)";

constexpr const char* kOpenCvXml = R"(<?xml version="1.0"?>
<opencv_storage>
<s>"hello world"</s>
<n>5</n>
<r>1.0000000000000001e-01</r>
<nan>.Nan</nan>
<inf>-.Inf</inf>
<m type_id="opencv-matrix">
  <rows>2</rows>
  <cols>2</cols>
  <dt>d</dt>
  <data>
    1.5000000000000000e+00 2. 3. 4.</data></m>
<e type_id="opencv-matrix">
  <rows>1</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    1.5000000000000000e+00</data></e>
<imagelist>
"left01.jpg"
"right01.jpg"
</imagelist>
</opencv_storage>
)";

TEST(FileStorageYaml, ReadsWhatOpenCvWrites) {
    const FsDocument doc = parseFileStorage(kOpenCvYaml, "x.yml");
    EXPECT_EQ(doc.format, StorageFormat::kYaml);
    const FsNode& root = doc.root;
    ASSERT_TRUE(root.find("s"));
    EXPECT_EQ(root.find("s")->kind, FsNode::Kind::kString);
    EXPECT_EQ(root.find("s")->text, "hello world");
    EXPECT_EQ(root.find("n")->kind, FsNode::Kind::kInt);
    EXPECT_EQ(root.find("n")->integer, 5);
    EXPECT_EQ(root.find("r")->real, 0.1);
    EXPECT_TRUE(std::isnan(root.find("nan")->real));
    EXPECT_TRUE(std::isinf(root.find("inf")->real));
    const FsMatrix m = toMatrix(doc, *root.find("m"), "m");
    EXPECT_EQ(m.rows, 2);
    EXPECT_EQ(m.cols, 2);
    EXPECT_EQ(m.depth, 'f');
    EXPECT_EQ(m.data, (std::vector<double>{1.5, 2, 3, 4}));
    EXPECT_EQ(root.find("m")->line, 8);
    const FsMatrix v = toMatrix(doc, *root.find("v"), "v");
    EXPECT_EQ(v.data, (std::vector<double>{1, 2, 3}));
    const FsNode& images = *root.find("images");
    ASSERT_EQ(images.kind, FsNode::Kind::kSeq);
    ASSERT_EQ(images.items.size(), 2u);
    EXPECT_EQ(images.items[1].text, "right 01.jpg");
    EXPECT_EQ(images.items[1].line, 20);
}

TEST(FileStorageXml, ReadsWhatOpenCvWrites) {
    const FsDocument doc = parseFileStorage(kOpenCvXml, "x.xml");
    EXPECT_EQ(doc.format, StorageFormat::kXml);
    const FsNode& root = doc.root;
    EXPECT_EQ(root.find("s")->text, "hello world");
    EXPECT_EQ(root.find("n")->integer, 5);
    EXPECT_EQ(root.find("r")->real, 0.1);
    EXPECT_TRUE(std::isnan(root.find("nan")->real));
    EXPECT_EQ(root.find("inf")->real, -INFINITY);
    const FsMatrix m = toMatrix(doc, *root.find("m"), "m");
    EXPECT_EQ(m.data, (std::vector<double>{1.5, 2, 3, 4}));
    EXPECT_EQ(toMatrix(doc, *root.find("e"), "e").data, std::vector<double>{1.5});
    const FsNode& list = *root.find("imagelist");
    ASSERT_EQ(list.items.size(), 2u);
    EXPECT_EQ(list.items[0].text, "left01.jpg");
    EXPECT_EQ(root.find("e")->line, 14);
}

TEST(FileStorageYaml, FlowCollectionsNestedBlocksAndComments) {
    const char* text = R"(%YAML 1.0
# a comment
a: { x: 1, y: [ 2, 3,
      4 ] }   # trailing comment
b:
   c: 'it''s'
   d:
   - 1
   - k: 2
     j: "q\"uote"
e: -.5
f: +3
g: 1e999
h: 0x10
...
ignored: after end
)";
    const FsDocument doc = parseFileStorage(text, "t.yml");
    const FsNode& a = *doc.root.find("a");
    EXPECT_EQ(a.find("x")->integer, 1);
    EXPECT_EQ(a.find("y")->items.size(), 3u);
    EXPECT_EQ(a.find("y")->items[2].line, 4);
    const FsNode& b = *doc.root.find("b");
    EXPECT_EQ(b.find("c")->text, "it's");
    const FsNode& d = *b.find("d");
    ASSERT_EQ(d.items.size(), 2u);
    EXPECT_EQ(d.items[1].find("k")->integer, 2);
    EXPECT_EQ(d.items[1].find("j")->text, "q\"uote");
    EXPECT_EQ(doc.root.find("e")->real, -0.5);
    EXPECT_EQ(doc.root.find("f")->integer, 3);
    EXPECT_EQ(doc.root.find("g")->kind, FsNode::Kind::kReal);
    EXPECT_TRUE(std::isinf(doc.root.find("g")->real));
    EXPECT_EQ(doc.root.find("h")->kind, FsNode::Kind::kString);  // not a decimal number
    EXPECT_EQ(doc.root.find("ignored"), nullptr);
}

TEST(FileStorageYaml, SyntaxErrorsNameTheLine) {
    expectFormatError([] { parseFileStorage("a: 1\n  b: 2\n", "f.yml"); },
                      {"f.yml:2:", "unexpected indentation"});
    expectFormatError([] { parseFileStorage("a: 1\na: 2\n", "f.yml"); },
                      {"f.yml:2:", "key 'a'", "duplicate key (first defined at line 1)"});
    expectFormatError([] { parseFileStorage("a: [1, 2\nb: 3\n", "f.yml"); },
                      {"f.yml:2:", "key 'a'", "expected ',' or ']'"});
    expectFormatError([] { parseFileStorage("a: [1, 2,\n 3", "f.yml"); },
                      {"f.yml:2:", "file ends inside a '[' opened at line 1"});
    expectFormatError([] { parseFileStorage("a: \"open\nb: 1\n", "f.yml"); },
                      {"f.yml:1:", "string not closed"});
    expectFormatError([] { parseFileStorage("a: 1\njunk\n", "f.yml"); },
                      {"f.yml:2:", "expected 'key: value'"});
    expectFormatError([] { parseFileStorage("a:\n\t- 1\n", "f.yml"); }, {"f.yml:2:", "tab"});
    expectFormatError([] { parseFileStorage("a: &x 1\n", "f.yml"); }, {"anchors"});
    expectFormatError([] { parseFileStorage("a: |\n  text\n", "f.yml"); }, {"block scalars"});
    expectFormatError([] { parseFileStorage("a: b: c\n", "f.yml"); }, {"f.yml:1:", "same line"});
    expectFormatError([] { parseFileStorage("a: [1, 2] x\n", "f.yml"); }, {"unexpected text 'x'"});
    expectFormatError([] { parseFileStorage("- 1\n- 2\n", "f.yml"); }, {"top level is a sequence"});
    expectFormatError([] { parseFileStorage("a: 1\n---\nb: 2\n", "f.yml"); }, {"f.yml:2:", "second document"});
    expectFormatError([] { parseFileStorage("  \n\n", "f.yml"); }, {"empty"});
    expectFormatError([] { parseFileStorage("%YAML:1.0\n---\n# only a comment\n", "f.yml"); },
                      {"holds no keys"});
}

TEST(FileStorageXml, SyntaxErrorsNameTheLine) {
    expectFormatError([] { parseFileStorage("<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1</b>\n", "f.xml"); },
                      {"f.xml:3:", "</b> closes <a> opened at line 3"});
    expectFormatError([] { parseFileStorage("<opencv_storage>\n<a>1\n2\n", "f.xml"); },
                      {"f.xml:", "file ends inside <a> opened at line 2"});
    expectFormatError([] { parseFileStorage("<other>\n</other>\n", "f.xml"); },
                      {"f.xml:1:", "root element is <other>"});
    expectFormatError([] { parseFileStorage("<opencv_storage><a>1</a><a>2</a></opencv_storage>", "f.xml"); },
                      {"key 'a'", "duplicate key"});
    expectFormatError([] { parseFileStorage("<opencv_storage>\n<!-- never closed\n<a>1</a>", "f.xml"); },
                      {"f.xml:2:", "comment"});
    expectFormatError([] { parseFileStorage("<opencv_storage><a>&bogus;</a></opencv_storage>", "f.xml"); },
                      {"unknown entity"});
    expectFormatError([] { parseFileStorage("<opencv_storage><a><b>1</b>2</a></opencv_storage>", "f.xml"); },
                      {"mixes text"});
    expectFormatError([] { parseFileStorage("<opencv_storage></opencv_storage>\n<x/>", "f.xml"); },
                      {"f.xml:2:", "after </opencv_storage>"});
}

TEST(FileStorageMatrix, ShapeAndTypeErrors) {
    auto matrixOf = [](const char* text) {
        const FsDocument doc = parseFileStorage(text, "m.yml");
        return toMatrix(doc, *doc.root.find("m"), "m");
    };
    expectFormatError([&] { matrixOf("m: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: d\n   data: [ 1, 2, 3 ]\n"); },
                      {"m.yml:5:", "key 'm'", "'data' has 3 values, but rows*cols = 2*2 = 4"});
    expectFormatError([&] { matrixOf("m: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: 3d\n   data: [ 1 ]\n"); },
                      {"m.yml:4:", "'dt' must be one of"});
    expectFormatError([&] { matrixOf("m: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: d\n   data: [ 1, x ]\n"); },
                      {"m.yml:5:", "must be a number", "'x'"});
    expectFormatError([&] { matrixOf("m: !!opencv-matrix\n   rows: 0\n   cols: 2\n   dt: d\n   data: []\n"); },
                      {"m.yml:2:", "'rows' must be an integer"});
    expectFormatError([&] { matrixOf("m: !!opencv-matrix\n   cols: 2\n   dt: d\n   data: [1, 2]\n"); },
                      {"m.yml:1:", "has no 'rows'"});
    expectFormatError([&] { matrixOf("m: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: i\n   data: [ 1.5 ]\n"); },
                      {"integer type"});
    expectFormatError([&] { matrixOf("m: !!opencv-nd-matrix\n   sizes: [1]\n   dt: d\n   data: [1]\n"); },
                      {"expected an opencv-matrix, found type 'opencv-nd-matrix'"});
    expectFormatError([&] { matrixOf("m: text\n"); }, {"expected a matrix, found a string"});
    expectFormatError([&] { matrixOf("m: [[1, 2], [3]]\n"); }, {"every row"});
    // Plain sequences are accepted for hand-written files.
    EXPECT_EQ(matrixOf("m: [1, 2, 3]\n").rows, 3);
    EXPECT_EQ(matrixOf("m: [[1, 2], [3, 4], [5, 6]]\n").cols, 2);
}

TEST(FileStorageWriter, RoundTripsExactlyInBothFormats) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1e3, 1e3);
    for (StorageFormat format : {StorageFormat::kYaml, StorageFormat::kXml}) {
        std::vector<double> data(37);
        for (double& d : data) d = u(rng) * std::pow(10.0, int(rng() % 20) - 10);
        data[3] = 0;
        data[4] = -0.0;
        data[5] = 42;
        data[6] = 1e-300;
        FileStorageWriter w(format);
        w.comment("a comment -- with dashes\nand two lines");
        w.integer("count", -17);
        w.real("pi", M_PI);
        w.string("name", "a \"quoted\" <name> & more");
        w.matrix("M", 37, 1, data);
        w.matrix("one", 1, 1, std::vector<double>{2.5});
        const std::string text = w.finish();
        const FsDocument doc = parseFileStorage(text, "w");
        EXPECT_EQ(doc.root.find("count")->integer, -17);
        EXPECT_EQ(doc.root.find("pi")->real, M_PI);
        EXPECT_EQ(doc.root.find("name")->text, "a \"quoted\" <name> & more");
        const FsMatrix m = toMatrix(doc, *doc.root.find("M"), "M");
        EXPECT_EQ(m.data, data) << text;
        EXPECT_EQ(toMatrix(doc, *doc.root.find("one"), "one").data, std::vector<double>{2.5});
    }
    EXPECT_EQ(formatReal(3), "3.");
    EXPECT_EQ(formatReal(0.5), "5.0000000000000000e-01");
    EXPECT_THROW(FileStorageWriter(StorageFormat::kYaml).integer("bad key", 1), std::invalid_argument);
}

TEST(FileStorageFiles, ReadErrorsNameTheFile) {
    expectFormatError([] { readFileStorage("/nonexistent/calib.yml"); },
                      {"/nonexistent/calib.yml", "cannot open"});
    const std::string dir = test::scratchDir();
    const std::string gz = dir + "/st_fs_test.yml.gz";
    writeFileAtomically(gz, std::string("\x1f\x8b\x08\x00junk", 8));
    expectFormatError([&] { readFileStorage(gz); }, {"gzip"});
    const std::string nul = dir + "/st_fs_nul.yml";
    writeFileAtomically(nul, std::string("a: 1\nb: \0\n", 10));
    expectFormatError([&] { readFileStorage(nul); }, {":2:", "NUL"});
    expectFormatError([] { storageFormatFromName("calib.json"); }, {"calib.json", ".yml"});
    expectFormatError([&] { writeFileAtomically("/nonexistent/dir/x.yml", "a: 1\n"); }, {"cannot create"});
}

}  // namespace
}  // namespace st
