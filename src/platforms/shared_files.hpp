#pragma once
// Where the program's shipped files are: the robot descriptions (robots/) and the data
// (data/: the IT&E maps, the predefined controllers), under share/tres of the prefix tres is
// installed in, or of its build tree (where CMake links them from the source tree). Found
// from the location of the binary that holds this code (the program, a program linking the
// libraries, or the Python module), never from the working directory.
#include <filesystem>
#include <string>

namespace tres::platforms {

// The first `share/tres` found beside the binary or a folder above it (P/bin/tres finds
// P/share/tres; build/tres and build/python/tres/... find build/share/tres). core::InputError
// naming where it looked when there is none.
std::filesystem::path shared_directory();
// shared_directory()/data/NAME, its links resolved; the file need not exist.
std::filesystem::path data_file(const std::string& name);
// shared_directory()/robots, its links resolved.
std::filesystem::path robots_directory();

}  // namespace tres::platforms
