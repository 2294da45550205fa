#pragma once

// Runs stereotrackd (or another program) as a child process for the daemon tests, with
// its stderr captured to a file and the environment given.
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "core/clock.h"

namespace st::test {

class ChildProcess {
public:
    ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                 const std::string& stderrPath, const std::string& stdoutPath = "/dev/null")
        : stderrPath_(stderrPath) {
        pid_ = fork();
        if (pid_ == 0) {
            const int err = open(stderrPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            const int out = open(stdoutPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            dup2(err, 2);
            dup2(out, 1);
            for (const auto& e : env) putenv(strdup(e.c_str()));
            std::vector<char*> args;
            for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
            args.push_back(nullptr);
            execv(args[0], args.data());
            _exit(127);
        }
    }
    ~ChildProcess() {
        if (pid_ > 0 && !exited_) {
            kill(pid_, SIGKILL);
            int status;
            waitpid(pid_, &status, 0);
        }
    }

    pid_t pid() const { return pid_; }
    void signal(int sig) const { kill(pid_, sig); }

    // Waits up to timeoutMs; returns the exit code, 128+signal, or -1 if still running.
    int wait(int timeoutMs) {
        const int64_t end = monotonicNs() + int64_t(timeoutMs) * 1'000'000;
        for (;;) {
            int status;
            const pid_t r = waitpid(pid_, &status, WNOHANG);
            if (r == pid_) {
                exited_ = true;
                return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            }
            if (monotonicNs() > end) return -1;
            usleep(5000);
        }
    }

    std::string stderrText() const {
        std::ifstream in(stderrPath_);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }

private:
    pid_t pid_ = -1;
    bool exited_ = false;
    std::string stderrPath_;
};

}  // namespace st::test
