#include "task_pool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>

#include "caustica/baker/error.h"
#include "text_file.h"

extern char** environ;

namespace caustica::cli {
namespace {

// The log's last non-empty line: what a failed command said.
std::string lastLine(const std::string& log) {
  std::string text;
  try {
    text = readTextFile(log);
  } catch (const Error&) {
    return "(no log)";
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

// Starts argv with stdout and stderr to `log`; the child's pid, or -1.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

}  // namespace

std::size_t runTasks(std::vector<Task>& tasks, int jobs, const std::function<void(const Task&)>& report) {
  using Clock = std::chrono::steady_clock;
  std::map<pid_t, std::size_t> running;
  std::vector<Clock::time_point> started(tasks.size());
  std::size_t failed = 0;
  auto finish = [&](Task& t, bool ok, const std::string& error) {
    t.state = ok ? Task::State::Done : Task::State::Failed;
    t.error = error;
    failed += ok ? 0 : 1;
    report(t);
  };
  for (;;) {
    // 1. Skip what waits on a failure; start what is ready, up to `jobs` at once.
    bool waiting = false;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      Task& t = tasks[i];
      if (t.state != Task::State::Waiting) continue;
      bool ready = true, blocked = false;
      for (std::size_t d : t.after) {
        ready = ready && tasks[d].state == Task::State::Done;
        blocked = blocked || tasks[d].state == Task::State::Failed || tasks[d].state == Task::State::Skipped;
      }
      if (blocked) {
        t.state = Task::State::Skipped;
        ++failed;
        report(t);
        continue;
      }
      waiting = true;
      if (!ready || int(running.size()) >= jobs) continue;
      started[i] = Clock::now();
      const pid_t pid = spawn(t.argv, t.log);
      if (pid < 0) {
        finish(t, false, "cannot start " + t.argv[0]);
        continue;
      }
      t.state = Task::State::Running;
      running[pid] = i;
    }
    if (running.empty()) {
      if (!waiting) break;
      continue;  // a skip or a start failure changed the states: look again
    }
    // 2. Wait for one to end.
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Task& t = tasks[it->second];
    t.seconds = std::chrono::duration<double>(Clock::now() - started[it->second]).count();
    running.erase(it);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      finish(t, false, lastLine(t.log));
      continue;
    }
    try {
      if (t.then) t.then();
      finish(t, true, {});
    } catch (const Error& e) {
      finish(t, false, e.what());
    }
  }
  return failed;
}

}  // namespace caustica::cli
