// Cleanup of an interrupted run. SIGINT, SIGTERM and SIGHUP remove the staging folder of the run's output
// (DIR.partial-PID) and then end the process by the same signal, so the caller sees "killed by SIGINT"
// (a shell reports 128 + N: 130, 143, 129) and a shell loop around gearopt stops as it should.
//
// Design (async-signal safety): the handler only write()s the signal number into a pipe. A helper thread
// started at program start blocks on that pipe; it does the removal with ordinary code (std::filesystem is
// not async-signal-safe and must not run inside a handler), then restores the default action and re-raises
// the signal. The handler may run on any thread (the BLAS library starts threads of its own before main),
// so no signal mask is needed. A signal that was ignored when gearopt started (nohup, a background job of
// a non-interactive shell) stays ignored.
#pragma once

#include <filesystem>

namespace gearopt::app {

/// Installs the handlers and starts the helper thread; call once at the start of main.
void install_interrupt_cleanup();

/// Registers a staging folder to remove on a signal (a folder that is gone by then is skipped).
void remove_on_interrupt(const std::filesystem::path& staging);

/// Call before main returns: if a signal arrived, waits for the helper thread to end the process, so an
/// interrupted run never exits with an ordinary code.
void finish_interrupt_cleanup();

}  // namespace gearopt::app
