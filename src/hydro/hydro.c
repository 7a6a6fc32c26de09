/* hydro.c - what every method shares: the interaction list (faces for SVPH, pairs for SPH), the
   accelerations m_i dv_i/dt = sum F (method.md 5.1), and the compatible specific-energy update with
   Owen's pairwise weights (method.md 5.4), which conserves total energy to round-off. */
#include <svph/private/svphimpl.h>

PetscErrorCode SVPHInteractionsReserve(SVPHInteractions *ia, PetscInt dim, PetscInt n)
{
  PetscFunctionBeginUser;
  ia->dim = dim;
  if (n <= ia->nalloc) PetscFunctionReturn(PETSC_SUCCESS);
  {
    PetscInt  *a, *b, nn = PetscMax(n, 2 * ia->nalloc);
    PetscReal *F;
    PetscCall(PetscMalloc3(nn, &a, nn, &b, nn * dim, &F));
    if (ia->n) {
      PetscCall(PetscArraycpy(a, ia->a, ia->n));
      PetscCall(PetscArraycpy(b, ia->b, ia->n));
      PetscCall(PetscArraycpy(F, ia->F, ia->n * dim));
    }
    PetscCall(PetscFree3(ia->a, ia->b, ia->F));
    ia->a      = a;
    ia->b      = b;
    ia->F      = F;
    ia->nalloc = nn;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SVPHInteractionsDestroy(SVPHInteractions *ia)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree3(ia->a, ia->b, ia->F));
  ia->n = ia->nalloc = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/*@C
   SVPHAccelerationsFromInteractions - a_i = (1/m_i) sum_f F_if with F_bf = -F_af (method.md 5.1)

   Level: developer
@*/
PetscErrorCode SVPHAccelerationsFromInteractions(SVPH svph)
{
  SVPHParticles           p   = svph->p;
  const PetscInt          dim = svph->dim;
  const SVPHInteractions *ia  = &svph->ia;

  PetscFunctionBeginUser;
  PetscCall(PetscArrayzero(svph->a, p->nlocal * dim));
  SVPHReactionsZero(p, dim, svph->a);
  for (PetscInt k = 0; k < ia->n; k++) {
    const PetscInt a = ia->a[k], q = SVPHPartner(p, ia->b[k]);
    for (PetscInt d = 0; d < dim; d++) svph->a[a * dim + d] += ia->F[k * dim + d];
    if (q >= 0)
      for (PetscInt d = 0; d < dim; d++) svph->a[q * dim + d] -= ia->F[k * dim + d];
  }
  PetscCall(SVPHGhostsReduce(p, dim, MPI_SUM, svph->a)); /* the reactions computed on other ranks */
  for (PetscInt i = 0; i < p->nlocal; i++)
    for (PetscInt d = 0; d < dim; d++) svph->a[i * dim + d] /= p->m[i];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Owen's energy split weight of side i (method.md 5.4); the other side gets exactly 1 - w. */
static inline PetscReal EnergyWeight(PetscReal ui, PetscReal uo, PetscReal mi, PetscReal mo, PetscReal du, PetscReal dt)
{
  const PetscReal Delta = uo - ui, E = mi * du * dt, beta = mi / (mi + mo);
  const PetscReal s     = du > 0 ? 1.0 : (du < 0 ? -1.0 : 0.0);
  const PetscReal ws    = 0.5 * (1.0 + Delta * s / (PetscAbsReal(Delta) + 0.5));
  const PetscReal chi   = PetscAbsReal(ui - uo) / (PetscAbsReal(ui) + PetscAbsReal(uo) + 1.0e-50);
  PetscReal       alpha, wm;
  if (Delta * E >= 0.0) {
    alpha = PetscMin(PetscMax(mi * Delta * E / (E * E + 1.0e-50), 0.0), 1.0);
    wm    = alpha + beta * (1.0 - alpha);
  } else {
    alpha = PetscMin(PetscMax(-mo * Delta * E / (E * E + 1.0e-50), 0.0), 1.0);
    wm    = beta * (1.0 - alpha);
  }
  return chi * wm + (1.0 - chi) * ws;
}

/* The positivity cap of a cooling pair's split (-svph_energy_split_cap phi; docs/stiff.md 3.10): the pair
   loses W > 0 this step, side a pays w W and side b (1 - w) W. A side that would pay more than phi of its
   own thermal energy U = m max(u, 0) pays phi U, the other side the rest; if that is more than phi of the
   other side's U too, both pay the same fraction of their U (w = U_a / (U_a + U_b), the adiabatic
   weights). w + (1 - w) = 1 either way: energy is conserved to round-off. Returns the weight of a; *capped
   is set when it differs from w. */
static inline PetscReal EnergyWeightCap(PetscReal w, PetscReal W, PetscReal Ua, PetscReal Ub, PetscReal ma, PetscReal mb, PetscReal phi, PetscBool *capped)
{
  const PetscReal Ca = phi * Ua, Cb = phi * Ub;
  PetscReal       wc = w;

  *capped = PETSC_FALSE;
  if (w * W > Ca) wc = Ca / W;                      /* a is short: it pays its cap */
  else if ((1.0 - w) * W > Cb) wc = 1.0 - Cb / W;   /* b is short */
  else return w;
  if (wc * W > Ca || (1.0 - wc) * W > Cb) wc = Ua + Ub > 0.0 ? Ua / (Ua + Ub) : ma / (ma + mb); /* both short */
  *capped = PETSC_TRUE;
  return wc;
}

/*@C
   SVPHCompatibleEnergy - u^{n+1} = u^n + dt sum_f w_if F_if . (v_o - v_i)^{n+1/2} / m_i with the stored
   mid-step interactions and accelerations (method.md 5.4, 7.3); books the work and impulse of wall
   and open faces so that the reported drifts stay meaningful. The weights w_if are Owen's (or
   -svph_energy_split's), limited on a cooling pair by -svph_energy_split_cap (EnergyWeightCap(): no side
   pays more than that fraction of its m u through one face in one step; docs/stiff.md 3.10)

   Input Parameters:
+  svph - the solver, holding the mid-step interactions and accelerations
.  dt - the step
-  Xn - the start-of-step state (packed), for v^n and u^n

   Output Parameter:
.  Xnew - the end-of-step state; its u entries are overwritten

   Level: developer
@*/
PetscErrorCode SVPHCompatibleEnergy(SVPH svph, PetscReal dt, const PetscReal Xn[], PetscReal Xnew[])
{
  SVPHParticles           p   = svph->p;
  const PetscInt          dim = svph->dim, bs = 2 * dim + 2, nl = p->nlocal, n = nl + p->nghost;
  const SVPHInteractions *ia  = &svph->ia;
  PetscReal              *vh  = svph->work, *un = svph->work + n * dim, *du = svph->work + n * (dim + 1), *ud = svph->work + n * (dim + 2);
  const PetscBool         pdv = (PetscBool)(svph->energy_split == SVPH_SPLIT_PDV);

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(SVPH_Energy, 0, 0, 0, 0));
  /* the boundary work and impulse of this attempt; TS svph books them only if the step is accepted */
  svph->Wb_try   = 0.0;
  svph->ncap_try = 0;
  for (PetscInt d = 0; d < SVPH_MAX_DIM; d++) svph->Ib_try[d] = 0.0;
  for (PetscInt i = 0; i < nl; i++) {
    for (PetscInt d = 0; d < dim; d++) vh[i * dim + d] = Xn[i * bs + dim + d] + 0.5 * dt * svph->a[i * dim + d];
    un[i] = Xn[i * bs + 2 * dim];
    du[i] = 0.0;
    ud[i] = PetscAbsReal(svph->udot[i]) * p->m[i]; /* the particle's own pdV (and viscous) energy rate at mid-step */
  }
  PetscCall(SVPHGhostsScatter(p, dim, SVPH_GHOST_VECTOR, vh));
  PetscCall(SVPHGhostsScatter(p, 1, SVPH_GHOST_COPY, un));
  if (pdv) PetscCall(SVPHGhostsScatter(p, 1, SVPH_GHOST_COPY, ud));
  SVPHReactionsZero(p, 1, du);
  for (PetscInt k = 0; k < ia->n; k++) {
    const PetscInt   a = ia->a[k], b = ia->b[k], q = SVPHPartner(p, b);
    const PetscReal *F = &ia->F[k * dim];
    if (b < 0) { /* open face: no partner, no thermal work; the kinetic work is boundary work */
      svph->Wb_try += dt * SVPHDot(dim, F, &vh[a * dim]);
      for (PetscInt d = 0; d < dim; d++) svph->Ib_try[d] += dt * F[d];
      continue;
    }
    {
      PetscReal dv[SVPH_MAX_DIM], dua, w;
      for (PetscInt d = 0; d < dim; d++) dv[d] = vh[b * dim + d] - vh[a * dim + d];
      dua = SVPHDot(dim, F, dv) / p->m[a];
      if (pdv) w = ud[a] + ud[b] > 0.0 ? ud[a] / (ud[a] + ud[b]) : p->m[a] / (p->m[a] + p->m[b]);
      else if (svph->energy_split == SVPH_SPLIT_ADIABATIC && dua < 0.0) {
        /* a cooling pair: each side pays in proportion to its thermal energy m u (the same fraction of both,
           as in an adiabatic expansion of equal dV/V): a cold particle loses in proportion to what it has */
        const PetscReal Ua = p->m[a] * PetscMax(un[a], 0.0), Ub = p->m[b] * PetscMax(un[b], 0.0);
        w = Ua + Ub > 0.0 ? Ua / (Ua + Ub) : p->m[a] / (p->m[a] + p->m[b]);
      } else w = EnergyWeight(un[a], un[b], p->m[a], p->m[b], dua, dt);
      if (svph->energy_cap > 0.0 && dua < 0.0) { /* a cooling pair: no side pays more than the cap of its m u */
        PetscBool capped;
        w = EnergyWeightCap(w, -dua * p->m[a] * dt, p->m[a] * PetscMax(un[a], 0.0), p->m[b] * PetscMax(un[b], 0.0), p->m[a], p->m[b], svph->energy_cap, &capped);
        svph->ncap_try += capped;
      }
      du[a] += w * dua;
      if (q >= 0) du[q] += (1.0 - w) * dua * p->m[a] / p->m[q];
      else { /* wall image: the real particle's work through the wall face */
        svph->Wb_try += dt * (SVPHDot(dim, F, &vh[a * dim]) + w * dua * p->m[a]);
        for (PetscInt d = 0; d < dim; d++) svph->Ib_try[d] += dt * F[d];
      }
    }
  }
  PetscCall(SVPHGhostsReduce(p, 1, MPI_SUM, du));
  for (PetscInt i = 0; i < nl; i++) Xnew[i * bs + 2 * dim] = un[i] + dt * du[i];
  PetscCall(PetscLogFlops(20.0 * ia->n));
  PetscCall(PetscLogEventEnd(SVPH_Energy, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}
