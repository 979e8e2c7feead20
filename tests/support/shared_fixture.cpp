#include "tests/support/shared_fixture.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>

#include "core/files.hpp"
#include "tests/support/lasyn_program.hpp"

namespace lasyn::testing_support {

namespace fs = std::filesystem;

fs::path shared_fixture(const std::string& name, const std::function<void(const fs::path&)>& make) {
  const fs::path dir = lasyn_binary().parent_path() / "test-fixtures" / name;
  fs::create_directories(dir.parent_path());
  const int lock = ::open((dir.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0)
    throw std::runtime_error("cannot lock " + dir.string() + ".lock");
  const std::string build =
      std::to_string(fs::last_write_time(lasyn_binary()).time_since_epoch().count());
  try {
    if (!fs::exists(dir / "made") || read_file(dir / "made") != build) {
      fs::remove_all(dir);
      fs::create_directories(dir);
      make(dir);
      write_file(dir / "made", build);
    }
  } catch (...) {
    ::close(lock);
    throw;
  }
  ::close(lock);  // releases the lock
  return dir;
}

}  // namespace lasyn::testing_support
