// A run's output files, all or none: each is written to a temporary file beside
// it, and only when every one is complete are they renamed into place, with the
// files they replace restored if a rename fails. Outputs are compared with the
// inputs and with each other as files (device and inode, or the real path of a
// file still to be made), not as strings.
#ifndef MARSCHNER_TOOLS_OUTPUT_FILES_H
#define MARSCHNER_TOOLS_OUTPUT_FILES_H

#include <stdexcept>
#include <string>
#include <vector>

namespace marschner_tools {

// What went wrong, with the user's path in the message.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class OutputFiles {
public:
    // Checks every output (empty strings are skipped) against the inputs and the
    // other outputs, refuses a directory or a missing folder, and makes each
    // output's temporary file, so that a run that cannot write fails before it
    // works. Throws OutputError naming the user's path.
    OutputFiles(const std::vector<std::string> &inputs, const std::vector<std::string> &outputs);
    OutputFiles(const OutputFiles &) = delete;
    OutputFiles &operator=(const OutputFiles &) = delete;
    // Removes every temporary file not committed.
    ~OutputFiles();

    // The temporary file to write in place of the output `path` (one of those
    // given); it keeps path's extension, so format dispatch by name still works.
    const std::string &temporary(const std::string &path) const;

    // A message that names a temporary file, rewritten to name its output.
    std::string user_message(std::string message) const;

    // Renames every temporary into place; on a failure puts back what was
    // replaced, removes what was new, and throws OutputError.
    void commit();

private:
    struct Entry {
        std::string path, temp;
    };
    std::vector<Entry> entries_;
    bool committed_ = false;
};

} // namespace marschner_tools

#endif
