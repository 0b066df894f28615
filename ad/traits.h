// Type functions over the scalar types estimator code is instantiated with (float, packets,
// Var<float>, Var<packet>): their primal value, mask and index types, and lane count.
#pragma once

#include <type_traits>

#include <psdr/ad/packet.h>
#include <psdr/ad/var.h>

namespace psdr::ad {

template <class T>
struct ScalarTraits {
    using Value = T;  // float or a float packet
    static constexpr bool taped = false;
};
template <class V>
struct ScalarTraits<Var<V>> {
    using Value = V;
    static constexpr bool taped = true;
};

template <class T>
using value_t = typename ScalarTraits<T>::Value;
template <class T>
using mask_t = mask_of<value_t<T>>;
template <class T>
using index_t = index_of<value_t<T>>;
template <class T>
inline constexpr int lanes_of = lanes_v<value_t<T>>;
template <class T>
inline constexpr bool is_taped = ScalarTraits<T>::taped;

// Start a new path contribution: clears the thread-local tape of T (no-op for untaped T).
template <class T>
inline void begin_path() {
    if constexpr (is_taped<T>) Tape<value_t<T>>::local().clear();
}

// Tape of a taped type T (Var<float> or Var<packet>).
template <class T>
inline Tape<value_t<T>>& tape_of() {
    return Tape<value_t<T>>::local();
}

}  // namespace psdr::ad
