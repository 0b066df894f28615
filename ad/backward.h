// The reverse sweep as estimators call it: seed a path contribution with its detached weight,
// scatter the parameter adjoints into a gradient buffer, or read one parameter's derivative.
#pragma once

#include <type_traits>

#include <psdr/ad/gradient.h>
#include <psdr/ad/packet.h>
#include <psdr/ad/tape.h>
#include <psdr/ad/var.h>

namespace psdr::ad {

// Sweep only: afterwards derivative(i) / Tape::adjoint are valid until the tape is cleared.
template <class V>
PSDR_AD_INLINE void backward(const Var<V>& out, const std::type_identity_t<Var<V>>& seed) {
    Tape<V>::local().backward(out.node, seed.val);
}

// Sweep and scatter into g. The seed is used as a value only (it is detached by definition).
template <class V>
PSDR_AD_INLINE void backward(const Var<V>& out, const std::type_identity_t<Var<V>>& seed, GradientBuffer& g) {
    Tape<V>& tape = Tape<V>::local();
    tape.backward(out.node, seed.val);
    tape.scatter(g);
}

// Packets with divergent paths: lanes outside `active` get a zero seed, so they scatter nothing
// even if their values are NaN or inf.
template <Pack V>
PSDR_AD_INLINE void backward(const Var<V>& out, const std::type_identity_t<Var<V>>& seed, mask_of<V> active,
                             GradientBuffer& g) {
    backward(out, Var<V>(select(active, seed.val, V{})), g);
}

// d(out)/d(param) of the last sweep: float for scalar tapes, one value per lane for packets.
template <class V>
PSDR_AD_INLINE V derivative(ParamIndex param) {
    return Tape<V>::local().derivative(param);
}

}  // namespace psdr::ad
