#pragma once
// The coarse pattern of Hierarchy::remap kept where it holds and mended where it does not
// (hierarchy_remap.cpp). Once the dam break's particles move, a new coupling between two
// aggregates appears somewhere nearly every step, and aggregates appear and disappear with the
// rows at the free surface; a full galerkin() of the level for a handful of changed rows was most
// of a remap late in the surge (docs/history/solver-log.md, "Session 13: the coarse rows patched").
#include <span>
#include <vector>

#include "pamg/csr.hpp"

namespace pamg::detail {

// The coarse pattern of the last step in this step's coarse numbering: new row c is old row
// old_row[c] (-1: an empty row, a new aggregate), its columns renumbered, the columns of old
// rows that no new row continues dropped (an aggregate that disappeared has no terms). Built into
// spare and swapped with coarse (the old arrays become the spare); the values are left to the
// values pass. False, coarse unchanged, when the renumbering is not increasing (then a row would
// not stay sorted): Hierarchy::remap's carry() keeps the old aggregates in their order, so it is.
bool renumber_pattern(std::span<const index_t> old_row, CsrMatrix& coarse, CsrMatrix& spare);

// The coarse rows flagged in `changed` built anew from the fine level `a` and its aggregates
// (members_ptr/members: Level's) as galerkin() builds them (the coarse columns in increasing
// order, each sum in fine-row then fine-column order), the other rows of coarse kept as they
// are: into spare, swapped with coarse. So coarse is galerkin(a, aggregates) bitwise when the
// kept rows held (galerkin_values). Returns whether every rebuilt row has a positive diagonal.
bool patch_rows(const CsrView& a, std::span<const index_t> aggregate,
                std::span<const index_t> members_ptr, std::span<const index_t> members,
                std::span<const unsigned char> changed, CsrMatrix& coarse, CsrMatrix& spare);

}  // namespace pamg::detail
