#pragma once

#include <memory>
#include <string>

#include "app/pipeline.h"

namespace st {

// JSON Lines: one object per frame pair, e.g.
// {"pair":0,"t":12.345678,"left_seq":0,"right_seq":0,"latency_us":412.0,"targets":[
//  {"name":"red","state":"tracked","confidence":0.98,"position":[0.1,-0.02,1.25],
//   "left":[371.2,228.9],"right":[307.1,228.9]}]}
// "position" is in metres in the left camera's optical frame (x right, y down, z
// forward) and null when the target has no 3-D fix; centroids are null when not seen.
// CSV: a header line, then one row per target per frame pair (empty fields when absent).
enum class TextFormat { kJsonl, kCsv };

// Writes to `path` ("-" for standard output). Returns nullptr and sets `error` when
// the file cannot be opened. Each batch is formatted into a fixed buffer and written
// with one write() call; nothing is allocated per batch.
std::unique_ptr<PoseSink> openTextSink(TextFormat format, const std::string& path, std::string& error);

// Formats one batch (exposed for tests); returns the number of bytes written to `out`.
size_t formatJsonl(const PoseBatch& batch, char* out, size_t capacity);
size_t formatCsv(const PoseBatch& batch, char* out, size_t capacity);
extern const char kCsvHeader[];

}  // namespace st
