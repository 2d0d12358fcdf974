#pragma once
// Output files that are whole or absent: an interrupted run (killed while
// writing, out of disk) never leaves a truncated file that a reader takes
// for a complete one.
#include <sstream>
#include <string>

namespace evar
{
  /**
   * A file written in one piece: the text goes to a buffer; commit() (or the
   * destructor) writes it to '<path>.tmp' and renames that over @p path
   * (rename is atomic on POSIX file systems), so a reader sees the old file
   * or the new one, never a part. With Mode::append the existing file's text
   * is read first and the new text is added to it (CSV rows per step): the
   * file is rewritten whole each time, which costs its length, small for
   * per-step tables.
   *
   *   AtomicFile(dir + "/results.csv", AtomicFile::append) << row << '\n';
   */
  class AtomicFile : public std::ostringstream
  {
  public:
    enum Mode
    {
      replace,
      append
    };

    explicit AtomicFile(const std::string &path, Mode mode = replace);

    /** Writes and renames; throws (naming the file) if that fails. Once only.
     */
    void
    commit();

    /** Commits if commit() was not called; a failure is printed, not thrown. */
    ~AtomicFile() override;

    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &
    operator=(const AtomicFile &) = delete;

    /** Writes @p text to @p path in one piece (as AtomicFile). */
    static void
    write(const std::string &path, const std::string &text);

  private:
    std::string path;
    bool        committed = false;
  };
} // namespace evar
