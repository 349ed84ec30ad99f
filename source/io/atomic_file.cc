#include <deal.II/base/mpi.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/atomic_file.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * A stream buffer on a POSIX file descriptor that remembers the errno of
     * the first failing write(2), so that a failed output can say why (full
     * disk, file size limit, I/O error) rather than only that the stream
     * went bad.
     */
    class FileBuffer : public std::streambuf
    {
    public:
      explicit FileBuffer(const int fd)
          : fd(fd)
          , buffer(1 << 16)
      {
        setp(buffer.data(), buffer.data() + buffer.size());
      }

      /** errno of the first failed write, 0 if none failed. */
      int
      error() const
      {
        return first_error;
      }

    protected:
      int_type
      overflow(const int_type c) override
      {
        if (!drain())
          return traits_type::eof();
        if (!traits_type::eq_int_type(c, traits_type::eof()))
          {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
          }
        return traits_type::not_eof(c);
      }

      int
      sync() override
      {
        return drain() ? 0 : -1;
      }

    private:
      /** Write out the buffered characters; false once a write failed. */
      bool
      drain()
      {
        if (first_error != 0)
          return false;
        const char *p = pbase();
        while (p < pptr())
          {
            const ssize_t n = ::write(fd, p, pptr() - p);
            if (n < 0 && errno == EINTR)
              continue;
            if (n <= 0)
              {
                first_error = (n < 0) ? errno : EIO;
                return false;
              }
            p += n;
          }
        setp(buffer.data(), buffer.data() + buffer.size());
        return true;
      }

      const int         fd;
      std::vector<char> buffer;
      int               first_error = 0;
    };

    /**
     * fsync(2) @p fd, retried on EINTR; true on success or where the file
     * system does not support it (EINVAL, EROFS: nothing to make durable).
     */
    bool
    sync_descriptor(const int fd)
    {
      int r;
      do
        r = ::fsync(fd);
      while (r != 0 && errno == EINTR);
      return r == 0 || errno == EINVAL || errno == EROFS;
    }

    /** fsync the directory that holds @p filename (its entries: a rename
     * into it); true on success or where that is not supported. */
    bool
    sync_directory_of(const std::string &filename)
    {
      std::string directory =
        std::filesystem::path(filename).parent_path().string();
      if (directory.empty())
        directory = ".";
      const int fd =
        ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd < 0)
        return errno == EACCES; // a directory we may write but not read
      const bool ok    = sync_descriptor(fd);
      const int  saved = errno;
      ::close(fd);
      errno = saved;
      return ok;
    }

    /**
     * Create @p directory if needed and check that a file can be created in
     * it: the reason it cannot be used, empty if it can.
     */
    std::string
    directory_problem(const std::string &directory)
    {
      std::error_code ec;
      std::filesystem::create_directories(directory, ec);
      if (ec)
        return "cannot create it: " + ec.message();
      if (!std::filesystem::is_directory(directory, ec))
        return "it exists and is not a directory";
      const std::string probe =
        directory + "/.alesph_write_check." + std::to_string(::getpid());
      const int fd =
        ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
      if (fd < 0)
        return std::string("cannot create a file in it: ") +
               std::strerror(errno);
      ::close(fd);
      ::unlink(probe.c_str());
      return "";
    }
  } // namespace

  std::string
  full_path(const std::string &file)
  {
    std::error_code ec;
    const auto      absolute = std::filesystem::absolute(file, ec);
    return ec ? file : absolute.lexically_normal().string();
  }

  void
  write_file_atomically(const std::string                         &filename,
                        const std::string                         &tag,
                        const std::function<void(std::ostream &)> &writer)
  {
    const std::string temporary = filename + ".tmp." + tag;
    const int         fd =
      ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
      throw OutputError("cannot write output file '" + full_path(filename) +
                        "': cannot create '" + temporary +
                        "': " + std::strerror(errno));

    std::string reason;
    {
      FileBuffer   buffer(fd);
      std::ostream out(&buffer);
      try
        {
          writer(out);
          out.flush();
        }
      catch (const std::exception &e)
        {
          reason = e.what();
        }
      // the system's reason beats a library's "the stream is bad"
      if (buffer.error() != 0)
        reason = std::strerror(buffer.error());
      else if (reason.empty() && !out.good())
        reason = "the output stream reported an error";
    }
    // the data on the disk before the rename makes it visible: otherwise a
    // power loss could leave the new name on an empty or partial file
    if (reason.empty() && !sync_descriptor(fd))
      reason = std::string("fsync failed: ") + std::strerror(errno);
    if (::close(fd) != 0 && reason.empty())
      reason = std::string("closing it failed: ") + std::strerror(errno);
    if (reason.empty())
      {
        std::error_code ec;
        std::filesystem::rename(temporary, filename, ec);
        if (ec)
          reason = "cannot rename '" + temporary + "' onto it: " + ec.message();
        // and the directory entry of the rename itself
        else if (!sync_directory_of(filename))
          reason = std::string("fsync of its directory failed: ") +
                   std::strerror(errno);
      }
    if (!reason.empty())
      {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw OutputError("cannot write output file '" + full_path(filename) +
                          "': " + reason);
      }
  }

  void
  sync_file(const std::string &filename)
  {
    const int fd = ::open(filename.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      throw OutputError(
        "cannot write output file '" + full_path(filename) +
        "': cannot reopen it to fsync it: " + std::strerror(errno));
    std::string reason;
    if (!sync_descriptor(fd))
      reason = std::string("fsync failed: ") + std::strerror(errno);
    if (::close(fd) != 0 && reason.empty())
      reason = std::string("closing it failed: ") + std::strerror(errno);
    if (!reason.empty())
      throw OutputError("cannot write output file '" + full_path(filename) +
                        "': " + reason);
  }

  void
  rename_onto(const std::string &temporary, const std::string &filename)
  {
    std::string     reason;
    std::error_code ec;
    std::filesystem::rename(temporary, filename, ec);
    if (ec)
      reason = "cannot rename '" + temporary + "' onto it: " + ec.message();
    else if (!sync_directory_of(filename))
      reason =
        std::string("fsync of its directory failed: ") + std::strerror(errno);
    if (!reason.empty())
      {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw OutputError("cannot write output file '" + full_path(filename) +
                          "': " + reason);
      }
  }

  void
  sync_directory(const std::string &directory)
  {
    if (!sync_directory_of(directory + "/."))
      throw OutputError("cannot fsync the directory '" + full_path(directory) +
                        "': " + std::strerror(errno));
  }

  DirectoryLock::DirectoryLock(const std::string &directory,
                               const std::string &parameter,
                               const MPI_Comm     comm,
                               std::ostream      &log)
  {
    std::string refused, unsupported;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd < 0)
          unsupported = std::strerror(errno);
        else if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
          {
            if (errno == EWOULDBLOCK)
              refused = "a directory that no other alesph run is writing to "
                        "(another run holds the lock on " +
                        full_path(directory) +
                        "; wait for it to end or choose another directory)";
            else
              unsupported = std::strerror(errno);
            ::close(fd);
            fd = -1;
          }
      }
    refused = Utilities::MPI::broadcast(comm, refused, 0);
    if (!refused.empty())
      throw InputError(parameter, directory, refused);
    if (!unsupported.empty())
      log << "alesph: the output directory cannot be locked (" << unsupported
          << "): a second run into it would not be refused" << std::endl;
  }

  DirectoryLock::~DirectoryLock()
  {
    if (fd >= 0)
      ::close(fd); // releases the lock
  }

  void
  ensure_writable_directory(const std::string &directory,
                            const std::string &parameter,
                            const MPI_Comm     comm)
  {
    std::string problem;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      problem = directory_problem(directory);
    problem = Utilities::MPI::broadcast(comm, problem, 0);
    if (!problem.empty())
      throw InputError(parameter,
                       directory,
                       "a writable directory (" + problem + ")");
  }

  void
  throw_output_error_on_all_ranks(const std::string &error, const MPI_Comm comm)
  {
    if (Utilities::MPI::max(error.empty() ? 0u : 1u, comm) == 0)
      return;
    std::string what;
    for (const std::string &e : Utilities::MPI::all_gather(comm, error))
      if (!e.empty())
        what += (what.empty() ? "" : "; ") + e;
    throw OutputError(what);
  }
} // namespace alesph
