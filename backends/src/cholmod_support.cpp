#include "cholmod_support.h"

#include <vector>

namespace sqe {
namespace {

/// CHOLMOD's simplicial solves take columns j, j+1 (and j+2, j+3) as one block when
///   count(j) == count(j+1) + 1  and  row 1 of column j is j + 1,
/// and then read column j+1's rows from column j's: true of any symbolic factor (column j's rows
/// below j + 1 are column j+1's when the counts say so), but not once zeros are left out. True
/// when the kept rows of j and j+1 meet that test without being that pattern.
bool misread_as_block(const int* p, const int* i, const int* nz, const double* x, const std::vector<char>& keep_all,
                      int j) {
  auto kept = [&](int column, int q) { return keep_all[column] || q == p[column] || x[q] != 0.0; };
  auto count = [&](int column) {
    int c = 0;
    for (int q = p[column]; q < p[column] + nz[column]; ++q) c += kept(column, q);
    return c;
  };
  int a = p[j] + 1;  // column j's second kept row
  while (a < p[j] + nz[j] && !kept(j, a)) ++a;
  if (a == p[j] + nz[j] || i[a] != j + 1 || count(j) != count(j + 1) + 1) return false;
  int b = p[j + 1];  // column j+1's kept rows, from its diagonal, against column j's from a
  for (; a < p[j] + nz[j]; ++a) {
    if (!kept(j, a)) continue;
    while (!kept(j + 1, b)) ++b;
    if (i[a] != i[b]) return true;
    ++b;
  }
  return false;
}

}  // namespace

void make_simplicial_without_zeros(cholmod_factor* L, cholmod_common* common) {
  if (!L || !L->is_super || L->xtype != CHOLMOD_REAL) return;
  if (!cholmod_change_factor(CHOLMOD_REAL, /*to_ll=*/1, /*to_super=*/0, /*to_packed=*/1, /*to_monotonic=*/1, L,
                             common))
    return;
  // Structurally zero entries of a relaxed supernode come out of the factorisation as exact
  // zeros (sums of products with zeros); the diagonal, first in every column, stays. Columns
  // where leaving them out would be misread as a block (LSCM's decoupled u and v: exact zeros
  // in the true pattern too) keep all theirs, until no pair is misread; keeping everything
  // is the symbolic pattern, which is never misread.
  int* p = static_cast<int*>(L->p);
  int* i = static_cast<int*>(L->i);
  int* nz = static_cast<int*>(L->nz);
  double* x = static_cast<double*>(L->x);
  const int n = static_cast<int>(L->n);
  std::vector<char> keep_all(static_cast<size_t>(n), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 0; j + 1 < n; ++j)
      if (misread_as_block(p, i, nz, x, keep_all, j)) {
        keep_all[j] = keep_all[j + 1] = 1;
        changed = true;
      }
  }
  int next = 0;
  for (int j = 0; j < n; ++j) {
    const int begin = p[j], end = p[j] + nz[j];
    p[j] = next;
    for (int q = begin; q < end; ++q)
      if (keep_all[j] || q == begin || x[q] != 0.0) {
        i[next] = i[q];
        x[next++] = x[q];
      }
    nz[j] = next - p[j];
  }
  p[n] = next;
  cholmod_reallocate_factor(static_cast<size_t>(next), L, common);  // gives the rest back
}

}  // namespace sqe
