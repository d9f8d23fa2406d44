// Writing an output file so that a failure never leaves a partial file that looks complete:
// the content goes to "<path>.tmp<pid>" in the same folder, is flushed and checked, and is
// renamed onto `path` only when every byte was written. On any failure (folder not
// writable, disk full, I/O error, an exception thrown by `body`) the temporary file is
// removed, `path` is left as it was, and MocapError says "<kind> <path>: <why>" (the errno
// text: "No space left on device", "Read-only file system", ...).
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace cosim::mocap {

// `kind` prefixes the message ("TRC", "STO/MOT", "C3D", "SVG").
void WriteFileAtomically(const std::string& path, const std::string& kind,
                         const std::function<void(std::ostream&)>& body);

}  // namespace cosim::mocap
