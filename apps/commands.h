// Subcommands of the deepcap program; each is a thin layer over the library. Flags are parsed by
// main() before a command runs. Commands throw deepcap::Error on bad input; main() prints it on
// one line and exits non-zero.
#pragma once

#include <string>

#include <gflags/gflags.h>

#include "core/error.h"

#include "io/character_io.h"
#include "model/character.h"
#include "model/motion.h"

DECLARE_string(character);
DECLARE_string(landmarks);
DECLARE_string(marker_convention);

namespace deepcap {

int RunInfo();
int RunPose();
int RunBuildGraph();
int RunSynth();
int RunMvbl();
int RunMerge();
int RunCheckLabels();
int RunEval();
int RunTrain();
int RunInfer();
int RunRender();
int RunAdapt();
int RunKey();
int RunExport();
int RunImport();
int RunToEasyMocap();

// The per-frame sparse Cholesky (SuiteSparse, OpenBLAS) runs faster on one thread than with
// OpenMP threads spinning against each other on a small machine: one thread unless the user set
// OMP_NUM_THREADS. (Setting the variable from inside the program is too late: the OpenMP runtime
// reads it when it loads.)
void UseOneOpenMpThreadUnlessSet();

// The character named by --character (with --landmarks and --marker_convention).
Character LoadCharacterFromFlags();

}  // namespace deepcap
