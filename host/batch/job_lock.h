// One envbake at a time per job folder (docs/reliability.md). Two bakes that share an output folder (two shards,
// a re-run while the last is still going) each take <job folder>/.envbake.lock, an flock(2) lock, before they look
// at or write a job: the second waits, saying for whom, and then finds the job up to date or bakes it whole.
// The lock goes with the process, however it ends; the file stays and holds the last holder's pid.
#pragma once
#include <functional>
#include <string>

namespace envbake {

class JobFolderLock {
 public:
  // Creates the folder and takes its lock, calling onWait with a line saying for whom it waits when another process
  // holds it. In a folder this process may not write (EROFS, EACCES) it takes none: the job can only be skipped
  // there, or fail at its first write with the reason. Throws std::runtime_error naming the lock file and the OS reason when the lock cannot be made, and
  // StopRequested when a signal asks to stop while it waits.
  JobFolderLock(const std::string& jobDir, const std::function<void(const std::string&)>& onWait);
  ~JobFolderLock();
  JobFolderLock(const JobFolderLock&) = delete;
  JobFolderLock& operator=(const JobFolderLock&) = delete;

  bool waited() const { return waited_; }  // another process held it: what it saw before may have changed

 private:
  [[noreturn]] void failAndClose(const std::string& path, const char* what, int err);
  void recordHolder();
  int fd_ = -1;
  bool waited_ = false;
};

}  // namespace envbake
