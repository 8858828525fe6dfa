#pragma once
// The session's vocabulary shared by decode, protocol, control, session, analysis and ui
// without pulling any of them in (a leaf: the standard library only).
#include <string>

namespace sabci {

// One pairwise classifier's vote over a stimulus' sub-epochs (paper section 2.4: three pairwise
// LDAs, 2-of-3 vote): the pair's classes, the sub-epochs that chose the second, and the winner.
struct PairVotes {
  std::string a, b;
  int votes_b = 0, sub_epochs = 0;
  std::string winner;
};

}  // namespace sabci
