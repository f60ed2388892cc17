#pragma once
// The parameter descriptions of the built-in solvers (arcik/ik/params.hpp): one per XxxParams,
// used by its validate(), by the solver registry (scenes, --param) and by docs/solvers.md.
// Thread safety: reentrant; each returns a reference to an immutable object built on first use.

#include "arcik/ik/params.hpp"

namespace arcik {

struct AbcParams;
struct AcoParams;
struct BatParams;
struct GaParams;
struct LmParams;
struct PsoParams;
struct PsoLmParams;

const ParamDescription<AbcParams>& abcParameters();
const ParamDescription<AcoParams>& acoParameters();
const ParamDescription<BatParams>& batParameters();
const ParamDescription<GaParams>& gaParameters();
const ParamDescription<LmParams>& lmParameters();
const ParamDescription<PsoParams>& psoParameters();
const ParamDescription<PsoLmParams>& psoLmParameters();

}  // namespace arcik
