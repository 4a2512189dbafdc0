#include "io/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/limits.h"
#include "support/error_of.h"

using namespace plateau;
namespace fs = std::filesystem;
using plateau::test::error_of;

namespace {
fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("plateau_atomic_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}
void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }
size_t entries(const fs::path& dir) {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST(AtomicFile, OutputNamesAreCheckedForLengthAndExtension) {
    const std::string long_name(300, 'a');
    EXPECT_EQ(error_of([&] { io::check_output_name(long_name + ".png", "--png", {".png"}); }).substr(0, 40),
              "--png: '" + std::string(32, 'a'));
    EXPECT_NE(error_of([&] {
                  io::check_output_name(long_name + ".png", "--png", {".png"});
              }).find("the file name has 304 bytes; at most 223 are accepted"),
              std::string::npos);
    EXPECT_EQ(error_of([] { io::check_output_name("x.jpg", "output.exr", {".exr"}); }),
              "output.exr: 'x.jpg': expected a file name ending in .exr (not .jpg)");
    EXPECT_EQ(error_of([] { io::check_output_name("x", "output.png", {".png"}); }),
              "output.png: 'x': expected a file name ending in .png (it has no extension)");
    EXPECT_EQ(error_of([] { io::check_output_name("X.EXR", "output.exr", {".exr"}); }), "(no error)");
    EXPECT_EQ(error_of([] { io::check_output_name("a.png", "-o", {".exr", ".png"}); }), "(no error)");
}

TEST(AtomicFile, AGroupWritesAllItsFilesOrNone) {
    const fs::path dir = fresh_dir("group");
    {
        io::OutputGroup g;
        io::write_text_file((dir / "a.txt").string(), "a");
        io::write_text_file((dir / "b.txt").string(), "b");
        EXPECT_FALSE(fs::exists(dir / "a.txt"));  // nothing is in place before the group commits
        EXPECT_EQ(entries(dir), 2u);              // the two finished temporaries
        g.commit();
    }
    EXPECT_TRUE(fs::exists(dir / "a.txt"));
    EXPECT_TRUE(fs::exists(dir / "b.txt"));
    EXPECT_EQ(entries(dir), 2u);

    // The second file fails: the first, already finished, is not left behind either.
    EXPECT_THROW(
        {
            io::OutputGroup g;
            io::write_text_file((dir / "c.txt").string(), "c");
            io::write_text_file((dir / "no_such_dir" / "d.txt").string(), "d");
            g.commit();
        },
        Error);
    EXPECT_FALSE(fs::exists(dir / "c.txt"));
    EXPECT_EQ(entries(dir), 2u);

    // A rename that fails (the target is a non-empty directory) takes back what was renamed.
    fs::create_directories(dir / "f.txt" / "inside");
    EXPECT_THROW(
        {
            io::OutputGroup g;
            io::write_text_file((dir / "e.txt").string(), "e");
            io::write_text_file((dir / "f.txt").string(), "f");
            g.commit();
        },
        Error);
    EXPECT_FALSE(fs::exists(dir / "e.txt"));
    EXPECT_EQ(entries(dir), 3u);  // a.txt, b.txt, the directory f.txt
    fs::remove_all(dir);
}

// A process killed with SIGKILL cannot clean up; the next run that writes the same output
// removes what it left, and leaves the temporaries of live processes and of other outputs alone.
TEST(AtomicFile, StaleTemporariesOfTheSameOutputAreRemoved) {
    const fs::path dir = fresh_dir("stale");
    const std::string dead = "99999999";  // above any pid_max (2^22): no such process
    touch(dir / (".out.tmp-" + dead + "-0.exr"));
    touch(dir / (".out.tmp-" + dead + "-3.exr"));
    touch(dir / (".other.tmp-" + dead + "-0.exr"));
    touch(dir / ".out.tmp-1-0.exr");  // pid 1 is alive
    touch(dir / ".out.tmp-x-0.exr");  // not a temporary name
    EXPECT_EQ(io::remove_stale_temporaries((dir / "out.exr").string()), 2);
    EXPECT_FALSE(fs::exists(dir / (".out.tmp-" + dead + "-0.exr")));
    EXPECT_TRUE(fs::exists(dir / (".other.tmp-" + dead + "-0.exr")));
    EXPECT_TRUE(fs::exists(dir / ".out.tmp-1-0.exr"));
    EXPECT_TRUE(fs::exists(dir / ".out.tmp-x-0.exr"));
    io::write_text_file((dir / "other.exr").string(), "o");  // writing "other" removes its own
    EXPECT_FALSE(fs::exists(dir / (".other.tmp-" + dead + "-0.exr")));
    fs::remove_all(dir);
}

// SIGINT and SIGTERM remove the temporary files being written, then end the process with the
// signal (a shell sees 130 / 143).
TEST(AtomicFile, SignalsRemoveTemporariesBeingWritten) {
    for (int sig : {SIGINT, SIGTERM}) {
        const fs::path dir = fresh_dir("signal" + std::to_string(sig));
        int pipefd[2];
        ASSERT_EQ(::pipe(pipefd), 0);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            io::install_signal_cleanup();
            io::TemporaryFile a((dir / "a.exr").string());
            touch(a.path());
            io::OutputGroup g;
            io::TemporaryFile b((dir / "b.png").string());
            touch(b.path());
            b.commit();  // finished, waiting for the group
            const char ready = 1;
            if (::write(pipefd[1], &ready, 1) != 1) ::_exit(3);
            ::pause();
            ::_exit(4);
        }
        char ready = 0;
        ASSERT_EQ(::read(pipefd[0], &ready, 1), 1);
        EXPECT_EQ(entries(dir), 2u);
        ::kill(child, sig);
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        EXPECT_TRUE(WIFSIGNALED(status));
        if (WIFSIGNALED(status)) {
            EXPECT_EQ(WTERMSIG(status), sig);
        }
        EXPECT_EQ(entries(dir), 0u);
        ::close(pipefd[0]);
        ::close(pipefd[1]);
        fs::remove_all(dir);
    }
}

TEST(Limits, MemoryBeyondWhatIsAvailableIsRefused) {
    ASSERT_GT(limits::available_memory_bytes(), 0u);  // Linux: MemAvailable
    const std::string e = error_of([] { limits::check_memory(1e18, "the render (8x8)"); });
    EXPECT_EQ(e.substr(0, 42), "the render (8x8) needs 1000000000.0 GB of ");
    EXPECT_EQ(error_of([] { limits::check_memory(1e6, "a small job"); }), "(no error)");
}
