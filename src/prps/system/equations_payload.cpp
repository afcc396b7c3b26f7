// The equations of motion compiled for the cluster layouts of the payload attachment form (the
// paper's one-canopy system has its own file, equations_paper.cpp); split from the confluence
// form so the files compile in parallel.
#include "prps/system/equations_impl.hpp"

namespace prps::system {

template struct Equations<ClusterLayout<2, AttachmentForm::kPayload>>;
template struct Equations<ClusterLayout<3, AttachmentForm::kPayload>>;
template struct Equations<ClusterLayout<4, AttachmentForm::kPayload>>;
static_assert(kMaxCanopies == 4, "instantiate every N up to kMaxCanopies");

}  // namespace prps::system
