// The file an Imf::OutputFile writes to, through which every write error reaches
// the caller. OpenEXR's own file stream leaves errors in the C++ stream's buffer
// and OutputFile's destructor, which writes the offset table, swallows what its
// stream throws: with the file size limited, 1.3 wrote a truncated file and
// reported success. The first failure is kept here and thrown again by finish().
// Include after OpenEXR's ImfIO.h.
#ifndef MARSCHNER_TOOLS_EXR_STREAM_H
#define MARSCHNER_TOOLS_EXR_STREAM_H

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <ImfIO.h>

namespace marschner_tools {

class CheckedExrStream final : public Imf::OStream {
public:
    // Creates or truncates path (mode 0666 less the umask); throws std::runtime_error.
    explicit CheckedExrStream(const std::string &path) : Imf::OStream(path.c_str())
    {
        fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (fd_ < 0) throw std::runtime_error(std::string("cannot open for writing: ") + std::strerror(errno));
    }
    ~CheckedExrStream() override
    {
        if (fd_ >= 0) ::close(fd_);
    }
    void write(const char c[], int n) override
    {
        for (int done = 0; done < n;) {
            ssize_t w = ::write(fd_, c + done, static_cast<size_t>(n - done));
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) fail("write error");
            done += static_cast<int>(w);
            at_ += static_cast<uint64_t>(w);
        }
    }
    uint64_t tellp() override { return at_; }
    void seekp(uint64_t pos) override
    {
        if (::lseek(fd_, static_cast<off_t>(pos), SEEK_SET) < 0) fail("seek error");
        at_ = pos;
    }
    // Closes the file; throws the first failure of any write, seek or the close.
    // Call it after the OutputFile is destroyed.
    void finish()
    {
        int fd = fd_;
        fd_ = -1;
        if (fd >= 0 && ::close(fd) != 0 && error_.empty())
            error_ = std::string("close error: ") + std::strerror(errno);
        if (!error_.empty()) throw std::runtime_error(error_);
    }

private:
    [[noreturn]] void fail(const char *what)
    {
        if (error_.empty()) error_ = std::string(what) + ": " + std::strerror(errno ? errno : EIO);
        throw std::runtime_error(error_);
    }
    std::string error_;
    int fd_ = -1;
    uint64_t at_ = 0;
};

} // namespace marschner_tools

#endif
