#pragma once
// The one error type for malformed input (STYLE: verdicts are values, errors are exceptions).
// Thrown by readers, caught only by the CLI, which maps it to exit code 2.

#include <stdexcept>
#include <string>

namespace cairn {

class InputError : public std::runtime_error {
 public:
  // line and column are 1-based; 0 means "the whole file" (e.g. it cannot be opened).
  InputError(std::string file, int line, int column, std::string message)
      : std::runtime_error(format(file, line, column, message)),
        file_(std::move(file)),
        line_(line),
        column_(column),
        message_(std::move(message)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, int line, int column,
                            const std::string& message) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (line > 0 && column > 0) s += ":" + std::to_string(column);
    return s + ": " + message;
  }

  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

}  // namespace cairn
