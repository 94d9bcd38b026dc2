#include "stewart/io/object_path.h"
#include "stewart/io/message_text.h"

#include <stdexcept>

namespace stewart::io_detail {

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '/') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part.push_back(c);
    }
  }
  if (!part.empty()) parts.push_back(part);
  return parts;
}

std::string NormalizeObjectPath(const std::string& path, const char* what) {
  const std::string body = (!path.empty() && path.front() == '/') ? path.substr(1) : path;
  if (body.empty()) throw std::invalid_argument(std::string(what) + " is empty");
  std::string normalized;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = body.find('/', start);
    const std::string part =
        body.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == "..") {
      throw std::invalid_argument(std::string(what) + " " + Quote(path) +
                                  " has an empty, '.' or '..' component");
    }
    normalized += "/" + part;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return normalized;
}

std::string Absolute(const std::string& path) {
  if (path.empty()) return "/";
  return path.front() == '/' ? path : "/" + path;
}

}  // namespace stewart::io_detail
