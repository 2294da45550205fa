#pragma once

// Internal: the two syntaxes behind parseFileStorage(). Each returns the root map and
// throws FileFormatError naming `file` and the line.

#include <string>
#include <string_view>

#include "stereo/file_storage.h"

namespace st::detail {

FsNode parseYaml(std::string_view text, const std::string& file);
FsNode parseXml(std::string_view text, const std::string& file);

// Appends `value` under `key` to `map`, refusing a key that is already there.
void addMapEntry(FsNode& map, std::string key, FsNode value, const std::string& file);

}  // namespace st::detail
