#pragma once
// Typed errors for bad input. Each message is one line that names the file (where there is one)
// and the thing that is wrong, so the CLI can print it as it is and exit 2.
// Expected planning outcomes (no route, blocked) are values, never exceptions.

#include <stdexcept>
#include <string>

namespace mrpp {

/// Base of every error the library throws for bad input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A map file (or generator parameter set) that cannot be turned into a valid map.
class MapError : public Error {
 public:
  /// `source` is a file path or a short description such as "polytunnel generator".
  MapError(const std::string& source, const std::string& what)
      : Error(source + ": " + what), source_(source) {}
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

/// A name (node, planner, robot) that does not exist.
class UnknownNameError : public Error {
 public:
  using Error::Error;
};

/// A bad configuration value (fleet, duration, parameter).
class ConfigError : public Error {
 public:
  using Error::Error;
};

}  // namespace mrpp
