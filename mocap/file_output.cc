#include "mocap/file_output.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "mocap/marker_data.h"

namespace cosim::mocap {

void WriteFileAtomically(const std::string& path, const std::string& kind,
                         const std::function<void(std::ostream&)>& body) {
  // The content is made in memory first (an exception in `body` then leaves no file at all),
  // then written with POSIX calls so that the reason of a failure (errno) is exact.
  std::ostringstream content;
  body(content);
  const std::string bytes = std::move(content).str();
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  auto fail = [&](const std::string& what, int err, int fd) {
    if (fd >= 0) ::close(fd);
    std::remove(tmp.c_str());
    throw MocapError(kind + " " + path + ": " + what + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot open for writing", errno, -1);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed after " + std::to_string(done) + " of " + std::to_string(bytes.size()) + " bytes",
                     n < 0 ? errno : EIO, fd);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("write failed (fsync)", errno, fd);
  if (::close(fd) != 0) fail("write failed (close)", errno, -1);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file into place", errno, -1);
}

}  // namespace cosim::mocap
