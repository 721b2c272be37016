#pragma once
// `--isolate`: every trial in a forked child process. A plugin that crashes (segfault, abort) or
// never returns from a call takes only its own trial down: the child's death or a kill after the
// trial's wall-time budget becomes a failed outcome, and the study goes on. The child sends its
// TrialResult back through a pipe in the executors' wire format (result_to_json).
//
// Costs a fork per trial (about a millisecond here, on top of building the plant). Trials must not
// rely on state shared with the parent after the fork, which simtune's trials never do (each
// builds its own plant and controllers). Only the trials handed to an executor are isolated:
// tuning and bench trials, not calibrations or the compare stage's episodes.
#include <cstddef>
#include <memory>
#include <vector>

#include "exec/executor.hpp"

namespace simtune {

// `trial_timeout` [s] is the spec's episode.trial_timeout: a child still running after
// 1.5 x trial_timeout + 1 s (the episode loop stops a slow episode itself at trial_timeout; the
// rest is for building the plant) is killed and its trial fails with reason timeout. 0 = never.
SIMTUNE_API std::unique_ptr<TrialExecutor> make_isolated_executor(
    std::vector<const TrialFactory*> factories, std::size_t jobs, double trial_timeout);

}  // namespace simtune
