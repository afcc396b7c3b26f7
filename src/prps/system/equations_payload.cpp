// The equations of motion compiled for every layout of the payload attachment form (the paper's
// system is the first); split from the confluence form so the two compile in parallel.
#include "prps/system/equations_impl.hpp"

namespace prps::system {

template struct Equations<ClusterLayout<1, AttachmentForm::kPayload>>;
template struct Equations<ClusterLayout<2, AttachmentForm::kPayload>>;
template struct Equations<ClusterLayout<3, AttachmentForm::kPayload>>;
template struct Equations<ClusterLayout<4, AttachmentForm::kPayload>>;
static_assert(kMaxCanopies == 4, "instantiate every N up to kMaxCanopies");

}  // namespace prps::system
