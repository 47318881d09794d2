// All outputs or none (output_files.h).
#include "output_files.h"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace marschner_tools {

namespace {

std::string folder_of(const std::string &path)
{
    size_t slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

std::string name_of(const std::string &path)
{
    size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Which file a path names: its device and inode where it exists, else the real
// path of its folder and its name. Throws when the folder does not exist.
std::string identity(const std::string &path)
{
    struct stat st;
    if (stat(path.c_str(), &st) == 0)
        return "inode:" + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    char real[PATH_MAX];
    if (!realpath(folder_of(path).c_str(), real))
        throw OutputError(path + ": its folder " + folder_of(path) + " does not exist");
    return std::string("path:") + real + "/" + name_of(path);
}

// A new empty file beside path named NAME.tmp-XXXXXX.EXT, with the mode a plain
// create would give.
std::string make_temporary(const std::string &path, const char *tag)
{
    std::string folder = folder_of(path), name = name_of(path);
    size_t dot = name.rfind('.');
    std::string stem = dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
    std::string ext = dot == std::string::npos || dot == 0 ? "" : name.substr(dot);
    std::string tmpl = (path.find('/') == std::string::npos ? "" : folder + "/") + stem + tag +
                       "XXXXXX" + ext;
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    int fd = mkstemps(buf.data(), static_cast<int>(ext.size()));
    if (fd < 0)
        throw OutputError(path + ": cannot create a file in " + folder + ": " + std::strerror(errno));
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    close(fd);
    return std::string(buf.data());
}

} // namespace

OutputFiles::OutputFiles(const std::vector<std::string> &inputs,
                         const std::vector<std::string> &outputs)
{
    std::vector<std::string> input_ids, output_ids;
    for (const std::string &in : inputs) {
        struct stat st;
        input_ids.push_back(stat(in.c_str(), &st) == 0 ? identity(in) : std::string());
    }
    for (const std::string &out : outputs) {
        if (out.empty()) continue;
        struct stat st;
        if (stat(out.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
            throw OutputError(out + ": is a directory, not a file to write");
        std::string id = identity(out);
        for (size_t k = 0; k < inputs.size(); ++k)
            if (!input_ids[k].empty() && input_ids[k] == id)
                throw OutputError(out + ": is the input " + inputs[k] +
                                  "; an output may not overwrite an input");
        for (size_t k = 0; k < output_ids.size(); ++k)
            if (output_ids[k] == id)
                throw OutputError(out + ": is also the output " + entries_[k].path +
                                  "; each output needs a file of its own");
        output_ids.push_back(id);
        entries_.push_back({out, std::string()});
    }
    try {
        for (Entry &e : entries_) e.temp = make_temporary(e.path, ".tmp-");
    } catch (...) {
        for (Entry &e : entries_)
            if (!e.temp.empty()) std::remove(e.temp.c_str());
        throw;
    }
}

OutputFiles::~OutputFiles()
{
    if (committed_) return;
    for (const Entry &e : entries_) std::remove(e.temp.c_str());
}

const std::string &OutputFiles::temporary(const std::string &path) const
{
    for (const Entry &e : entries_)
        if (e.path == path) return e.temp;
    throw std::logic_error(path + ": not one of the outputs");
}

std::string OutputFiles::user_message(std::string message) const
{
    for (const Entry &e : entries_)
        for (size_t at = message.find(e.temp); at != std::string::npos;
             at = message.find(e.temp, at + e.path.size()))
            message.replace(at, e.temp.size(), e.path);
    return message;
}

void OutputFiles::commit()
{
    // Each replaced file is first moved to a backup beside it, so a failed
    // rename later can put every earlier output back as it was.
    std::vector<std::string> backups(entries_.size());
    size_t done = 0;
    std::string failure;
    for (; done < entries_.size(); ++done) {
        const Entry &e = entries_[done];
        struct stat st;
        if (lstat(e.path.c_str(), &st) == 0) {
            if (S_ISDIR(st.st_mode)) {
                failure = e.path + ": is a directory, not a file to write";
                break;
            }
            try {
                backups[done] = make_temporary(e.path, ".old-");
            } catch (const OutputError &err) {
                failure = err.what();
                break;
            }
            if (std::rename(e.path.c_str(), backups[done].c_str()) != 0) {
                failure = e.path + ": cannot move aside to replace it: " + std::strerror(errno);
                std::remove(backups[done].c_str());
                backups[done].clear();
                break;
            }
        }
        if (std::rename(e.temp.c_str(), e.path.c_str()) != 0) {
            failure = e.path + ": cannot rename the finished file into place: " + std::strerror(errno);
            if (!backups[done].empty()) std::rename(backups[done].c_str(), e.path.c_str());
            backups[done].clear();
            break;
        }
    }
    if (failure.empty()) {
        for (const std::string &b : backups)
            if (!b.empty()) std::remove(b.c_str());
        committed_ = true;
        return;
    }
    // Undo the outputs already in place, newest first, and drop the rest.
    for (size_t k = done; k-- > 0;) {
        if (!backups[k].empty()) std::rename(backups[k].c_str(), entries_[k].path.c_str());
        else std::remove(entries_[k].path.c_str());
    }
    for (size_t k = done; k < entries_.size(); ++k) std::remove(entries_[k].temp.c_str());
    committed_ = true; // nothing of ours is left to remove
    throw OutputError(failure + " (no output was written)");
}

} // namespace marschner_tools

// The C interface (output_files_c.h).
#include "output_files_c.h"

struct output_files {
    std::vector<std::string> outputs;
    std::unique_ptr<marschner_tools::OutputFiles> files;
};

namespace {

void copy_message(const char *message, char *error, size_t error_size)
{
    if (error && error_size) std::snprintf(error, error_size, "%s", message);
}

} // namespace

extern "C" output_files *output_files_open(const char *const *inputs, size_t input_count,
                                           const char *const *outputs, size_t output_count,
                                           char *error, size_t error_size)
{
    try {
        auto handle = std::make_unique<output_files>();
        std::vector<std::string> in(inputs, inputs + input_count);
        handle->outputs.assign(outputs, outputs + output_count);
        handle->files = std::make_unique<marschner_tools::OutputFiles>(in, handle->outputs);
        return handle.release();
    } catch (const std::exception &e) {
        copy_message(e.what(), error, error_size);
        return nullptr;
    }
}

extern "C" const char *output_files_temporary(const output_files *files, size_t k)
{
    return files->files->temporary(files->outputs.at(k)).c_str();
}

extern "C" int output_files_commit(output_files *files, char *error, size_t error_size)
{
    try {
        files->files->commit();
        return 1;
    } catch (const std::exception &e) {
        copy_message(e.what(), error, error_size);
        return 0;
    }
}

extern "C" void output_files_close(output_files *files) { delete files; }
