#pragma once

// A real single-node Slurm cluster on this machine, private to one test process: munged,
// slurmctld and slurmd run as children of the test with every socket, port, state directory and
// log inside a scratch directory, so the scripts of ci/slurm are tested against Slurm itself
// rather than a mock of sbatch. Nothing is read from /etc/slurm or /etc/munge and systemd is not
// involved. The daemons die with the test process (PR_SET_PDEATHSIG), so not even a crashed or
// killed test leaves a cluster running.
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/files.hpp"
#include "tests/support/command.hpp"

namespace lasyn::testing_support {

namespace fs = std::filesystem;

class SlurmCluster {
 public:
  // Why no cluster can run here, or "" when one can. slurmd must be root to start jobs (it
  // switches to the submitting user), so the cluster needs root; CI runs as root.
  static std::string unavailable_reason() {
    for (const char* program : {"/usr/sbin/munged", "/usr/sbin/mungekey", "/usr/sbin/slurmctld",
                                "/usr/sbin/slurmd", "/usr/bin/sbatch", "/usr/bin/squeue"}) {
      if (::access(program, X_OK) != 0)
        return std::string("no ") + program + " (ci/install-deps installs Slurm and munge)";
    }
    if (::geteuid() != 0) return "a Slurm cluster needs root (slurmd runs jobs as their user)";
    return "";
  }

  // Starts the cluster in `root` (created, and left for the caller to remove) and waits until
  // its node is idle. Throws std::runtime_error with the daemons' logs when a daemon exits or
  // the node is not idle within `timeout`.
  explicit SlurmCluster(const fs::path& root,
                        std::chrono::seconds timeout = std::chrono::seconds(60))
      : root_(root), timeout_(timeout) {
    try {
      start();
    } catch (...) {
      stop();
      throw;
    }
  }
  ~SlurmCluster() { stop(); }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  const fs::path& conf() const { return conf_; }
  int cpus() const { return cpus_; }
  static constexpr const char* kNode = "lasyn1";
  static constexpr const char* kPartition = "lasyn";

  // What a shell command needs to talk to this cluster, as a prefix: "SLURM_CONF=... ".
  std::string environment() const { return "SLURM_CONF=" + shell_quoted(conf_.string()) + " "; }
  CommandResult run(const std::string& command) const {
    return run_command(environment() + command);
  }

  // Polls until every job of `jobs` (comma-separated ids) has ended, then returns one line per
  // job or array task, "ID STATE" ("12_3 COMPLETED"). Throws after `timeout`, with the logs.
  std::vector<std::string> wait_for_jobs(const std::string& jobs,
                                         std::chrono::seconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::string last;
    while (true) {
      const CommandResult r =
          run("squeue --noheader --states=all --jobs=" + jobs + " --format='%i %T'");
      last = r.out + r.err;
      std::vector<std::string> lines = split_lines(r.out);
      const bool ended = r.exit_code == 0 && !lines.empty() &&
                         std::all_of(lines.begin(), lines.end(), [](const std::string& line) {
                           return final_states().count(line.substr(line.find(' ') + 1)) > 0;
                         });
      if (ended) return lines;
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("jobs " + jobs + " did not end in time; squeue: " + last + "\n" +
                                 logs());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  // The end of every daemon's log, for failure messages.
  std::string logs() const {
    std::string all;
    if (!fs::is_directory(root_ / "log")) return all;
    for (const auto& entry : fs::directory_iterator(root_ / "log")) {
      std::string text = read_file(entry.path());
      if (text.size() > 4000) text = "..." + text.substr(text.size() - 4000);
      all += "==== " + entry.path().string() + "\n" + text + "\n";
    }
    return all;
  }

  // The slurm.conf written for `root`, ports and machine; public so that tests can show it.
  std::string configuration() const { return read_file(conf_); }

 private:
  struct Daemon {
    std::string name;
    pid_t pid = -1;
  };

  static const std::set<std::string>& final_states() {
    static const std::set<std::string> states = {"BOOT_FAIL",     "CANCELLED", "COMPLETED",
                                                 "DEADLINE",      "FAILED",    "NODE_FAIL",
                                                 "OUT_OF_MEMORY", "PREEMPTED", "TIMEOUT"};
    return states;
  }

  static std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(line);
    return lines;
  }

  void start() {
    for (const char* dir : {"log", "run", "state", "spool"}) fs::create_directories(root_ / dir);
    // munged refuses a key others can read, and a socket directory others cannot enter.
    fs::create_directories(root_ / "munge");
    fs::permissions(root_ / "munge", fs::perms::owner_all);
    fs::permissions(root_ / "run", fs::perms::owner_all | fs::perms::group_read |
                                       fs::perms::group_exec | fs::perms::others_read |
                                       fs::perms::others_exec);
    run_checked("/usr/sbin/mungekey --create --bits=1024 --keyfile=" +
                shell_quoted((root_ / "munge/munge.key").string()));
    munge_socket_ = root_ / "run/munge.socket";
    spawn("munged", {"/usr/sbin/munged", "--foreground", "--socket=" + munge_socket_.string(),
                     "--key-file=" + (root_ / "munge/munge.key").string(),
                     "--log-file=" + (root_ / "log/munged.log").string(),
                     "--pid-file=" + (root_ / "run/munged.pid").string(),
                     "--seed-file=" + (root_ / "munge/munged.seed").string()});
    wait_until("munged to create its socket", [&] { return fs::exists(munge_socket_); });

    write_configuration();
    spawn("slurmctld", {"/usr/sbin/slurmctld", "-D", "-f", conf_.string()});
    wait_until("slurmctld to answer",
               [&] { return run("scontrol ping").out.find("UP") != std::string::npos; });
    spawn("slurmd", {"/usr/sbin/slurmd", "-D", "-f", conf_.string(), "-N", kNode});
    wait_until("the node to be idle", [&] {
      return run(std::string("sinfo --noheader --nodes=") + kNode + " --format=%T").out == "idle\n";
    });
  }

  // Free TCP ports now; the daemons bind them a moment later (a race other programs rarely win).
  static std::vector<int> free_ports(int count) {
    std::vector<int> sockets, ports;
    for (int i = 0; i < count; ++i) {
      const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_addr.s_addr = htonl(INADDR_ANY);
      socklen_t length = sizeof address;
      if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
          ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
        throw std::runtime_error("slurm_cluster.hpp: cannot find a free TCP port");
      sockets.push_back(fd);
      ports.push_back(ntohs(address.sin_port));
    }
    for (int fd : sockets) ::close(fd);
    return ports;
  }

  static std::string short_hostname() {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) return "localhost";
    const std::string host = name;
    return host.empty() ? "localhost" : host.substr(0, host.find('.'));
  }

  // The machine's CPUs and memory describe the node; config_overrides keeps slurmd from
  // draining it should its own count differ (containers report what they like).
  void write_configuration() {
    cpus_ = std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN));
    const long memory_mb = ::sysconf(_SC_PHYS_PAGES) / 1024 * ::sysconf(_SC_PAGESIZE) / 1024;
    const std::vector<int> ports = free_ports(2);
    const std::string dir = root_.string();
    conf_ = root_ / "slurm.conf";
    write_file(root_ / "plugstack.conf", "");
    std::ostringstream c;
    c << "# written by tests/support/slurm_cluster.hpp\n"
      << "ClusterName=lasyntest\n"
      << "SlurmctldHost=" << short_hostname() << "(127.0.0.1)\n"
      << "SlurmctldPort=" << ports[0] << "\n"
      << "SlurmdPort=" << ports[1] << "\n"
      << "SlurmUser=root\nSlurmdUser=root\n"
      << "AuthType=auth/munge\nCredType=cred/munge\n"
      << "AuthInfo=socket=" << munge_socket_.string() << "\n"
      << "StateSaveLocation=" << dir << "/state\n"
      << "SlurmdSpoolDir=" << dir << "/spool\n"
      << "SlurmctldPidFile=" << dir << "/run/slurmctld.pid\n"
      << "SlurmdPidFile=" << dir << "/run/slurmd.pid\n"
      << "SlurmctldLogFile=" << dir << "/log/slurmctld.log\n"
      << "SlurmdLogFile=" << dir << "/log/slurmd.log\n"
      << "PlugStackConfig=" << dir << "/plugstack.conf\n"
      << "SlurmctldDebug=info\nSlurmdDebug=info\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "JobAcctGatherType=jobacct_gather/none\n"
      << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n"
      << "SchedulerType=sched/builtin\n"
      // Start each job as soon as it can run rather than in batches every few seconds.
      << "SchedulerParameters=batch_sched_delay=0,sched_min_interval=0\n"
      << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
      << "MpiDefault=none\nSwitchType=switch/none\n"
      << "PropagateResourceLimits=NONE\n"
      << "ReturnToService=2\nKillWait=2\n"
      << "SlurmdParameters=config_overrides\n"
      << "NodeName=" << kNode << " NodeAddr=127.0.0.1 CPUs=" << cpus_ << " RealMemory=" << memory_mb
      << " State=UNKNOWN\n"
      << "PartitionName=" << kPartition << " Nodes=" << kNode
      << " Default=YES MaxTime=INFINITE State=UP\n";
    write_file(conf_, c.str());
  }

  // Starts `argv` as a child whose output goes to log/NAME.out and which dies with this process.
  void spawn(const std::string& name, const std::vector<std::string>& argv) {
    const std::string output = (root_ / "log" / (name + ".out")).string();
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("slurm_cluster.hpp: cannot fork for " + name);
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
        ::close(fd);
      }
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    daemons_.push_back({name, pid});
  }

  // "" while every daemon runs, else which one exited and how.
  std::string exited_daemon() {
    for (Daemon& d : daemons_) {
      int status = 0;
      if (d.pid > 0 && ::waitpid(d.pid, &status, WNOHANG) == d.pid) {
        d.pid = -1;
        return d.name + (WIFEXITED(status)
                             ? " exited with status " + std::to_string(WEXITSTATUS(status))
                             : " died of signal " + std::to_string(WTERMSIG(status)));
      }
    }
    return "";
  }

  void wait_until(const std::string& what, const std::function<bool()>& ready) {
    const auto deadline = std::chrono::steady_clock::now() + timeout_;
    while (!ready()) {
      const std::string exited = exited_daemon();
      if (!exited.empty() || std::chrono::steady_clock::now() > deadline) {
        throw std::runtime_error("slurm_cluster.hpp: gave up waiting for " + what + " (" +
                                 (exited.empty() ? "timed out" : exited) + ") in " +
                                 root_.string() + "\n" + logs());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  // Cancels every job so that no slurmstepd outlives the cluster, then stops the daemons in
  // reverse order: SIGTERM, and SIGKILL for any still running after a few seconds.
  void stop() {
    const bool controller_up = std::any_of(daemons_.begin(), daemons_.end(), [](const Daemon& d) {
      return d.name == "slurmctld" && d.pid > 0;
    });
    if (controller_up && !conf_.empty()) {
      run("scancel --user=" + std::to_string(::geteuid()));
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (std::chrono::steady_clock::now() < deadline) {
        const CommandResult r = run("squeue --noheader");
        if (r.exit_code != 0 || r.out.empty()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    for (auto d = daemons_.rbegin(); d != daemons_.rend(); ++d) {
      if (d->pid <= 0) continue;
      ::kill(d->pid, SIGTERM);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (::waitpid(d->pid, nullptr, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
          ::kill(d->pid, SIGKILL);
          ::waitpid(d->pid, nullptr, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      d->pid = -1;
    }
  }

  fs::path root_, conf_, munge_socket_;
  std::chrono::seconds timeout_;
  int cpus_ = 1;
  std::vector<Daemon> daemons_;
};

}  // namespace lasyn::testing_support
