#pragma once
// Image files of a folder or a glob pattern, in name order.

#include <filesystem>
#include <string>
#include <vector>

namespace yolotag::camera {

bool is_glob(const std::string& pattern);
bool is_image_file(const std::filesystem::path& path);
// Every image of `folder` (not recursive), sorted by file name.
std::vector<std::filesystem::path> list_folder(const std::filesystem::path& folder);
// Files matching a pattern whose wildcards (* ? [..]) are in the last component only.
std::vector<std::filesystem::path> list_glob(const std::filesystem::path& pattern);

}  // namespace yolotag::camera
