// A document (after `--set`) → the experiment: each run merged over the top
// level, each sweep point over its run, decoded, its profiles read,
// validated and serialised back. Internal to experiment/spec/.
#pragma once

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/document.h"

namespace stewart::spec_detail {

ExperimentSpec Resolve(const Document& doc);

}  // namespace stewart::spec_detail
