// The equations of motion of the paper's system (one canopy, payload form), in a file of its own:
// compiled beside the cluster layouts in one file, GCC's per-file inlining budget left it
// less inlined and its evaluation 29 % slower (BM_EomEvaluation 843 vs 650 ns side by side).
#include "prps/system/equations_impl.hpp"

namespace prps::system {

template struct Equations<PaperLayout>;

}  // namespace prps::system
