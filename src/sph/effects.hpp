#pragma once
// The compile-time effect policy of the step: which optional terms its passes contain. The step
// is instantiated once per valid combination (step.hpp), so that no pair loop tests a runtime
// flag (docs/theory.md §6).

namespace pierflow::sph {

// Compile-time effect policy: one combination per instantiation of the step.
template <bool Viscous, bool Yield, bool ArtificialViscosity, bool Repulsion, bool Closure,
          bool Implicit>
struct Effects {
  static_assert(Viscous || !Yield, "a yield stress needs the viscous stress pass");
  static_assert(Viscous || !Closure, "an eddy viscosity needs the viscous stress pass");
  static_assert(Viscous || !Implicit, "an implicit viscous step needs the viscous term");
  static constexpr bool viscous = Viscous;
  static constexpr bool yield = Yield;
  static constexpr bool artificial_viscosity = ArtificialViscosity;
  static constexpr bool repulsion = Repulsion;
  static constexpr bool closure = Closure;
  // the viscous term by backward Euler (viscous_solve.hpp) instead of with the other forces
  static constexpr bool implicit = Implicit;
  // a per-particle effective viscosity from the strain rate (the strain-rate pass)
  static constexpr bool strain_rate = Yield || Closure;
};

}  // namespace pierflow::sph
