// A long job's files (issue 15): the checks at its start, so a missing input or an output that
// cannot be written is refused before any work rather than after hours of it, and the whole-file
// writes that leave either the previous output or the new one at a path, never a part.
#pragma once

#include <string>

namespace ftncfm {

// Throws std::invalid_argument "<what> is not given" or "<what> '<path>' does not exist or is not
// a file".
void requireInputFile(const std::string& what, const std::string& path);

// An output file that a temporary + rename can write: `path` is no folder, device or other
// non-regular file, and its nearest existing folder is writable (missing folders are created when
// the file is written). Throws std::invalid_argument "<what> '<path>' cannot be written (<why>)".
void requireWritableFile(const std::string& what, const std::string& path);

// The same for an output folder: an existing `path` is a writable folder, a missing one has a
// writable nearest existing folder.
void requireWritableFolder(const std::string& what, const std::string& path);

// Writes bytes to a temporary file beside path, fsyncs it, renames it over path and fsyncs the
// directory, so a reader sees the old file or the new one, never a mix. Creates missing parent
// directories. Throws std::runtime_error "cannot write '<path>': <reason>" on failure (a full
// disk, a file-size limit); the temporary is removed and a previous file at path is untouched.
void writeFileAtomically(const std::string& path, const std::string& bytes);

// Deletes the temporaries "<path><marker><pid>" (pid: digits only) that writers killed before
// their rename (SIGKILL, a crash) left beside `path`, where no process `pid` runs here any more,
// so a killed run's partial file does not stay for good. A writer on another machine sharing the
// folder is not seen: its temporary would go too (the job's output folders are per machine).
void removeStaleTemporaries(const std::string& path, const std::string& marker);

// Ignores SIGXFSZ for the whole process (idempotent), so a write past the file-size limit
// (RLIMIT_FSIZE, `ulimit -f`) fails with EFBIG and the writer reports it naming the file, instead
// of the signal killing the process without a word.
void reportFileSizeLimitAsError();

}  // namespace ftncfm
