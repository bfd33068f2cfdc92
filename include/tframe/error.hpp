// tframe/error.hpp - the errors tframe throws about what it is given: one family, one
// message style (docs/errors.md).
//
//   std::runtime_error
//   └── tframe::Error                    every error below; what() is "tframe: <what>: <why>"
//       ├── InputFileError               a file that cannot be opened or read
//       ├── FormatError                  text or bytes that do not parse: ply::Error,
//       │   │                            JsonScreenError
//       │   └── ArchiveError             a cereal archive that is not the value asked for
//       ├── FrameMismatch                subscripts that do not chain (checked.hpp)
//       ├── FrameTreeError               a frame tree or chain file: RobotError, FrameGraphError
//       └── TrajectoryError              poses, times, TUM files, a time outside the range
//
//   try { ... } catch (const tframe::Error& e) { std::cerr << e.what() << '\n'; }
//
// The family has one root under std::runtime_error, and every class one base: a catch of
// std::runtime_error or std::exception still catches everything, which a class with two
// standard bases (say, runtime_error and invalid_argument) would break (an ambiguous
// base is not caught). Which built-in exception a Python user would catch (ValueError,
// OSError) is said by the Python classes, which do derive from both.
//
// What stays outside the family: a violated precondition on a function's arguments
// (a non-finite position handed to Frame, batches of different sizes, an index past the
// end) is std::invalid_argument / std::out_of_range as in the standard library, and
// memory is std::bad_alloc.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tframe {

namespace detail {

/// A message in the family's style, "tframe: <what>: <why>": a message that starts with
/// "tframe: " is kept, one that starts with a qualified name ("tframe::Trajectory: …",
/// "tframe.Frame: …") keeps the name without its "tframe::" ("tframe: Trajectory: …"),
/// any other is prefixed with "tframe: ".
inline std::string error_text(std::string message) {
    const std::string_view m = message;
    if (m.starts_with("tframe: ")) return message;
    if (m.starts_with("tframe::")) return "tframe: " + message.substr(8);
    if (m.starts_with("tframe.")) return "tframe: " + message.substr(7);
    return "tframe: " + message;
}

/// What an exception says without the family's "tframe: " (to quote it inside another
/// message: "rig.json: line 3: " + message_of(e)).
inline const char* message_of(const std::exception& e) noexcept {
    const char* m = e.what();
    return std::string_view(m).starts_with("tframe: ") ? m + 8 : m;
}

}  // namespace detail

/// The root of the errors tframe throws about its inputs. what() is "tframe: " followed
/// by what failed and where (a file, a line, a frame, a pose) and why.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(detail::error_text(message)) {}
    explicit Error(const char* message) : Error(std::string(message)) {}
    /// what() without its "tframe: ": "<what>: <why>".
    const char* message() const noexcept { return what() + 8; }
};

/// A file that cannot be opened or read (missing, a directory, a FIFO, a read error);
/// what() names the path. Python: tframe.InputFileError, an OSError.
class InputFileError : public Error {
public:
    using Error::Error;
};

/// Input that does not parse: a malformed file, record or value; what() names the file
/// (if any), the line or byte offset, and what was expected. Python: a ValueError.
class FormatError : public Error {
public:
    using Error::Error;
};

/// Frame subscripts that do not chain (checked.hpp, the default mismatch policy);
/// what() names both frames. Python: a ValueError.
class FrameMismatch : public Error {
public:
    using Error::Error;
};

/// A pose trajectory that cannot be built or evaluated: too few poses, times not
/// increasing, a time outside its range, a malformed TUM file. Python: a ValueError.
class TrajectoryError : public Error {
public:
    using Error::Error;
};

}  // namespace tframe
