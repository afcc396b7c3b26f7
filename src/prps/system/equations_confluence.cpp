// The equations of motion compiled for every layout of the confluence attachment form (one main
// riser, then the legs; see cluster_layout.hpp); split from the payload form so the two compile in
// parallel.
#include "prps/system/equations_impl.hpp"

namespace prps::system {

template struct Equations<ClusterLayout<1, AttachmentForm::kConfluence>>;
template struct Equations<ClusterLayout<2, AttachmentForm::kConfluence>>;
template struct Equations<ClusterLayout<3, AttachmentForm::kConfluence>>;
template struct Equations<ClusterLayout<4, AttachmentForm::kConfluence>>;
static_assert(kMaxCanopies == 4, "instantiate every N up to kMaxCanopies");

}  // namespace prps::system
