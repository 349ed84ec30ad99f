#pragma once

#include <deal.II/base/mpi.h>

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>

// Output files that survive a kill (README, "Output"): each file is written
// under a temporary name in its own directory and renamed onto its final
// name once it is complete, so that a reader or a killed run sees either the
// previous complete file or the new complete one, never a torn one.

namespace alesph
{
  /**
   * An output file that could not be written during a run (full disk, file
   * size limit, I/O error): the message names the file and the reason given
   * by the operating system.
   */
  class OutputError : public std::runtime_error
  {
  public:
    explicit OutputError(const std::string &what)
        : std::runtime_error(what)
    {
    }
  };

  /** @p file as an absolute, normalised path (for messages; @p file
   * itself if that fails). */
  std::string
  full_path(const std::string &file);

  /**
   * Write the file @p filename atomically: @p writer fills a stream on the
   * temporary file `filename.tmp.<tag>` (same directory, hence the same file
   * system); once the stream is flushed and the file closed without error,
   * the temporary is renamed onto @p filename, which on POSIX replaces the
   * old file in one step. Use a @p tag that no other process writing to the
   * same directory uses at the same time (the MPI rank).
   *
   * A kill at any moment leaves @p filename either as it was or complete;
   * at most the temporary is left behind. The temporary is fsync'ed before
   * the rename and the directory after it, so that a power loss or machine
   * crash too leaves either the old file or the complete new one, never the
   * new name on an empty or partial file.
   *
   * @throws OutputError naming @p filename and the reason (the system's
   * message for the failing call) if creating, writing, closing or renaming
   * fails; the temporary is then removed and @p filename left untouched.
   */
  void
  write_file_atomically(const std::string                         &filename,
                        const std::string                         &tag,
                        const std::function<void(std::ostream &)> &writer);

  /**
   * fsync(2) the file @p filename, written and closed by a library that
   * does not sync it (HDF5): it is reopened (read-only) for that. Every
   * process that wrote to the file should call it, so that its data is on
   * the disk before the file is renamed onto its final name.
   *
   * @throws OutputError naming @p filename and the reason if it fails.
   */
  void
  sync_file(const std::string &filename);

  /**
   * Rename the complete file @p temporary onto @p filename (which on POSIX
   * replaces an old file in one step) and fsync their directory: the second
   * half of write_file_atomically() for a file written by name (HDF5).
   *
   * @throws OutputError naming @p filename and the reason if it fails; the
   * temporary is then removed and @p filename left untouched.
   */
  void
  rename_onto(const std::string &temporary, const std::string &filename);

  /**
   * fsync(2) @p directory, so that the renames into it survive a power
   * loss (where the file system supports it).
   *
   * @throws OutputError naming @p directory and the reason if it fails.
   */
  void
  sync_directory(const std::string &directory);

  /**
   * One run per output directory (issue 24): rank 0 holds an exclusive
   * flock() on the directory itself (no file is created) for the lifetime
   * of this object, so that a second run into the same directory is
   * refused with an InputError naming @p parameter, on every rank
   * (collective), instead of interleaving its files with the first's. The
   * kernel drops the lock when the process ends, however it ends. A file
   * system without flock() support is used without the lock (one line on
   * @p log says so).
   */
  class DirectoryLock
  {
  public:
    DirectoryLock(const std::string &directory,
                  const std::string &parameter,
                  MPI_Comm           comm,
                  std::ostream      &log);
    ~DirectoryLock();
    DirectoryLock(const DirectoryLock &) = delete;
    DirectoryLock &
    operator=(const DirectoryLock &) = delete;

  private:
    int fd = -1;
  };

  /**
   * Collective over @p comm: make sure that @p directory exists (creating it
   * and its parents on rank 0) and that rank 0 can create a file in it
   * (checked by creating and removing an empty file, which also catches a
   * read-only file system and directories such as /proc where even root
   * cannot write).
   *
   * @throws InputError on every rank, naming @p parameter (the parameter
   * that gave the directory), @p directory and "a writable directory" with
   * the reason, if it cannot be used.
   */
  void
  ensure_writable_directory(const std::string &directory,
                            const std::string &parameter,
                            const MPI_Comm     comm);

  /**
   * Collective over @p comm: if @p error is non-empty on any rank, throw an
   * OutputError on every rank whose message joins the ranks' non-empty
   * errors, so that a write that fails on one rank stops all of them rather
   * than leaving the others waiting in the next collective operation.
   */
  void
  throw_output_error_on_all_ranks(const std::string &error,
                                  const MPI_Comm     comm);
} // namespace alesph
