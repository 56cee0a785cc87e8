#pragma once
// Problems found in a site file: each names the file, line, column and key path.
#include <stdexcept>
#include <string>
#include <vector>

namespace pierflow::site {

struct Diagnostic {
  std::string file;
  int line = 0;      // 1-based; 0 when the problem has no position (a file that cannot be read)
  int column = 0;    // 1-based
  std::string path;  // key path such as "piers[0].diameter_m"; empty for a YAML syntax error
  std::string message;
};

// "file:line:column: path: message" (parts that are unknown are left out).
std::string to_string(const Diagnostic& diagnostic);

// Thrown by load_site() and parse_site() with every problem found in the file.
class SiteError : public std::runtime_error {
 public:
  explicit SiteError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// A value of the site file that a stage after reading (the scene's) cannot use, named by its
// key path ("scene.inflow"); what() is "path: message". The driver reports it as a SiteError at
// the key's position in the file (Site::key_positions).
class KeyError : public std::invalid_argument {
 public:
  KeyError(std::string path, std::string message);
  const std::string& path() const noexcept { return path_; }
  const std::string& message() const noexcept { return message_; }

 private:
  std::string path_, message_;
};

}  // namespace pierflow::site
