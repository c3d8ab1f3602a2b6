#include "cholmod_support.h"

#include <vector>

namespace sqe {

void make_simplicial_without_zeros(cholmod_factor* L, cholmod_common* common) {
  if (!L || !L->is_super || L->xtype != CHOLMOD_REAL) return;
  if (!cholmod_change_factor(CHOLMOD_REAL, /*to_ll=*/1, /*to_super=*/0, /*to_packed=*/1, /*to_monotonic=*/1, L,
                             common))
    return;
  // Structurally zero entries of a relaxed supernode come out of the factorisation as exact
  // zeros (sums of products with zeros); the diagonal, first in every column, stays.
  int* p = static_cast<int*>(L->p);
  int* i = static_cast<int*>(L->i);
  int* nz = static_cast<int*>(L->nz);
  double* x = static_cast<double*>(L->x);
  const int n = static_cast<int>(L->n);
  std::vector<char> keep_all(static_cast<size_t>(n), 0);
  auto kept = [&](int column, int q) { return keep_all[column] || q == p[column] || x[q] != 0.0; };
  std::vector<int> count(static_cast<size_t>(n), 0);  // kept entries per column
  for (int j = 0; j < n; ++j)
    for (int q = p[j]; q < p[j] + nz[j]; ++q) count[j] += kept(j, q);
  // CHOLMOD's simplicial solves take columns j, j+1 (and j+2, j+3) as one block when
  //   count(j) == count(j+1) + 1  and  row 1 of column j is j + 1,
  // and then read column j+1's rows from column j's: true of any symbolic factor (column j's
  // rows below j + 1 are column j+1's when the counts say so), not always of the kept entries
  // (LSCM's decoupled u and v: exact zeros in the true pattern too). True when the kept rows of
  // j and j+1 meet that test without being that pattern.
  auto misread_as_block = [&](int j) {
    if (count[j] != count[j + 1] + 1) return false;
    int a = p[j] + 1;  // column j's second kept row
    while (a < p[j] + nz[j] && !kept(j, a)) ++a;
    if (a == p[j] + nz[j] || i[a] != j + 1) return false;
    for (int b = p[j + 1]; a < p[j] + nz[j]; ++a) {  // against column j+1's, from its diagonal
      if (!kept(j, a)) continue;
      while (!kept(j + 1, b)) ++b;
      if (i[a] != i[b++]) return true;
    }
    return false;
  };
  // Such a pair keeps all its entries (the symbolic pattern, never misread), which can make the
  // pair before it misread: look at that one again.
  for (int j = 0; j + 1 < n;) {
    if (!misread_as_block(j)) {
      ++j;
      continue;
    }
    keep_all[j] = keep_all[j + 1] = 1;
    count[j] = nz[j];
    count[j + 1] = nz[j + 1];
    j = j > 0 ? j - 1 : 0;
  }
  int next = 0;
  for (int j = 0; j < n; ++j) {
    const int start = next;
    for (int q = p[j]; q < p[j] + nz[j]; ++q)  // kept(j, q) reads p[j]: moved after the loop
      if (kept(j, q)) {
        i[next] = i[q];
        x[next++] = x[q];
      }
    p[j] = start;
    nz[j] = next - start;
  }
  p[n] = next;
  cholmod_reallocate_factor(static_cast<size_t>(next), L, common);  // gives the rest back
}

bool restore_supernodal_analysis(cholmod_factor*& factor, cholmod_factor* symbolic, cholmod_common* common) {
  if (!symbolic || !factor || factor->is_super) return factor != nullptr;
  cholmod_free_factor(&factor, common);
  factor = cholmod_copy_factor(symbolic, common);
  return factor != nullptr;
}

}  // namespace sqe
