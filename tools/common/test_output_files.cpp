// OutputFiles (output_files.h): outputs checked as files against inputs and each
// other; temporaries beside them with the extension kept; a commit that fails at
// its last rename puts back every earlier output as it was and leaves no file of
// its own behind.
#include "output_files.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

using marschner_tools::OutputError;
using marschner_tools::OutputFiles;

namespace {

int failures = 0;

void check(bool ok, const std::string &what)
{
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    failures += !ok;
}

void write(const std::string &path, const std::string &text) { std::ofstream(path) << text; }

std::string read(const std::string &path)
{
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return f ? s.str() : std::string("<missing>");
}

bool exists(const std::string &path)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0;
}

// Files in dir other than the ones named.
int strays(const std::string &dir, std::initializer_list<std::string> known)
{
    int n = 0;
    DIR *d = opendir(dir.c_str());
    for (dirent *e; d && (e = readdir(d));) {
        std::string name = e->d_name;
        if (name == "." || name == "..") continue;
        bool listed = false;
        for (const std::string &k : known) listed |= k == name;
        n += !listed;
    }
    if (d) closedir(d);
    return n;
}

template <class F> std::string error_of(F f)
{
    try {
        f();
    } catch (const OutputError &e) {
        return e.what();
    }
    return "";
}

} // namespace

int main()
{
    char tmpl[] = "/tmp/output-files-XXXXXX";
    std::string dir = mkdtemp(tmpl);
    std::string in = dir + "/in.csv", a = dir + "/a.json", b = dir + "/b.exr", c = dir + "/c.csv";
    write(in, "input");
    write(a, "old a");

    check(error_of([&] { OutputFiles f({in}, {dir + "/./in.csv"}); }).find("overwrite") !=
              std::string::npos,
          "an output naming the input another way is refused");
    check(error_of([&] { OutputFiles f({in}, {a, dir + "/../" + dir.substr(5) + "/a.json"}); })
                  .find("each output") != std::string::npos,
          "two outputs naming one file are refused");
    check(error_of([&] { OutputFiles f({}, {dir}); }).find("directory") != std::string::npos,
          "a directory is refused");
    check(strays(dir, {"in.csv", "a.json"}) == 0, "refusals leave no file");

    {
        OutputFiles f({in}, {a, b, c});
        const std::string &tb = f.temporary(b);
        check(tb.size() > 4 && tb.compare(tb.size() - 4, 4, ".exr") == 0 && exists(tb),
              "the temporary keeps the extension: " + tb);
        check(f.user_message("cannot write " + tb + " now") == "cannot write " + b + " now",
              "messages name the user's path");
        write(f.temporary(a), "new a");
        write(f.temporary(b), "new b");
        write(f.temporary(c), "new c");
        mkdir(c.c_str(), 0755); // c's place taken after the checks: its rename fails
        std::string e = error_of([&] { f.commit(); });
        check(e.find(c) != std::string::npos && e.find("no output was written") != std::string::npos,
              "the failed rename is reported: " + e);
        rmdir(c.c_str());
    }
    check(read(a) == "old a", "the replaced output is put back");
    check(!exists(b) && !exists(c), "the new outputs are removed");
    check(strays(dir, {"in.csv", "a.json"}) == 0, "no temporary or backup is left");

    {
        OutputFiles f({in}, {a, b});
        write(f.temporary(a), "new a");
        write(f.temporary(b), "new b");
        f.commit();
    }
    check(read(a) == "new a" && read(b) == "new b" && strays(dir, {"in.csv", "a.json", "b.exr"}) == 0,
          "a commit puts every output in place");
    {
        OutputFiles f({in}, {a});
        write(f.temporary(a), "unfinished");
    }
    check(read(a) == "new a" && strays(dir, {"in.csv", "a.json", "b.exr"}) == 0,
          "an uncommitted run changes nothing");

    for (const char *name : {"in.csv", "a.json", "b.exr"}) std::remove((dir + "/" + name).c_str());
    rmdir(dir.c_str());
    std::printf("test_output_files: %d failed\n", failures);
    return failures ? 1 : 0;
}
