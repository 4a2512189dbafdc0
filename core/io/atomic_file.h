// Plateau — outputs are written to a temporary name beside the target and renamed into place,
// so a failed or interrupted run never leaves a truncated file under the requested name.
//
// Temporary files are ".NAME.tmp-<pid>-<n>.EXT". They are removed when the write fails, when
// the process gets SIGINT, SIGTERM or SIGHUP (remove_temporaries_on_signals), and — for those a
// killed process (SIGKILL, power loss) left — by the next run that writes the same output,
// once no process of that pid is alive. An OutputGroup makes several files (EXR + PNG + OCIO
// config) appear together or not at all.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace plateau::io {

/// A temporary path in the same directory as `target`, keeping its extension (image writers
/// choose the format from it): "dir/.name.tmp-<pid>-<n>.ext".
std::string temporary_path_for(const std::string& target);

/// Renames `temporary` to `target` (atomic on POSIX); on failure removes `temporary` and throws.
void commit_file(const std::string& temporary, const std::string& target);

/// Writes text to `path` through a temporary file. Throws plateau::Error naming the path.
void write_text_file(const std::string& path, std::string_view content);

/// Throws plateau::Error, naming `what` and the path, when an output file cannot be created:
/// an empty name, a missing directory, a directory in its place, a name longer than
/// limits::kMaxFileNameBytes, or (when `extensions` is not empty) an extension that is not one
/// of `extensions` (".exr"; compared without regard to case) — the file's format is fixed by
/// what the option writes, and a name that says otherwise would mislead.
void check_writable_destination(const std::string& path, std::string_view what,
                                const std::vector<std::string>& extensions = {});
/// The checks of check_writable_destination that need no file system: the name's length and
/// extension.
void check_output_name(const std::string& path, std::string_view what, const std::vector<std::string>& extensions = {});

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every temporary file being
/// written and then end the process as the signal would have (signals set to be ignored stay
/// ignored). Call once, early in main.
void install_signal_cleanup();

/// Removes the temporary files of `target` that processes no longer running left behind.
/// Returns how many it removed. TemporaryFile calls it for every target.
int remove_stale_temporaries(const std::string& target);

/// Removes a temporary file when it goes out of scope unless released (commit succeeded).
class TemporaryFile {
public:
    explicit TemporaryFile(const std::string& target);
    ~TemporaryFile();
    TemporaryFile(const TemporaryFile&) = delete;
    TemporaryFile& operator=(const TemporaryFile&) = delete;
    const std::string& path() const { return m_temp; }
    /// Renames the temporary file to the target — or, while an OutputGroup is open, hands it to
    /// the group, which renames it with the others.
    void commit();

private:
    std::string m_target, m_temp;
    int m_slot = -1;
    bool m_done = false;
};

/// While an OutputGroup exists, every TemporaryFile::commit() of the process is deferred into
/// it; commit() then moves all files into place together. If the group is destroyed without
/// commit() (an exception), or a rename fails, none of its files is left: finished temporaries
/// are removed, and files it had already renamed are removed again.
class OutputGroup {
public:
    OutputGroup();
    ~OutputGroup();
    OutputGroup(const OutputGroup&) = delete;
    OutputGroup& operator=(const OutputGroup&) = delete;
    void commit();

    struct Entry {
        std::string temporary, target;
        int slot;
    };

private:
    std::vector<Entry> m_entries;
    OutputGroup* m_outer = nullptr;
    bool m_done = false;
    friend class TemporaryFile;
};

}  // namespace plateau::io
