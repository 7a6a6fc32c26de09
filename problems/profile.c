/* profile.c - helpers the problems share for their diagnostics of binned radial profiles. */
#include <svph/private/svphimpl.h>

/* The radius where a binned density profile (bins of width w: volume V[k], sum V rho VR[k], sum V r
   Vr[k]) crosses thr, scanning inwards from the outside: the outermost non-empty bin at or above thr,
   interpolated linearly towards the next non-empty bin outside it; -1 if no bin reaches thr. */
PetscReal SVPHProfileCrossing(PetscInt nb, const PetscReal V[], const PetscReal VR[], const PetscReal Vr[], PetscReal thr)
{
  PetscInt kout = -1;

  for (PetscInt k = nb - 1; k >= 0; k--) {
    if (V[k] <= 0.0) continue;
    if (VR[k] / V[k] >= thr) {
      const PetscReal rk = Vr[k] / V[k], dk = VR[k] / V[k];
      if (kout < 0) return rk;
      {
        const PetscReal ro = Vr[kout] / V[kout], d_o = VR[kout] / V[kout];
        return rk + (dk - thr) / (dk - d_o) * (ro - rk);
      }
    }
    kout = k;
  }
  return -1.0;
}
