//! What phase 1 keeps per cell of its nearest sources: one source, as a bit or as a number, and the set
//! of that one source (a [`BitSet`], or the lists' value). Once the tie completion has cleared the cells
//! where sources tie (and the sources' own cells), the same values name phase 2's regions: the cells
//! whose single nearest source is that source.

/// A kept source as its bit, in the layout whose words hold the tie sets of teams of at most 16
/// ([`super::BitSets`]): zero where no source reached the cell.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(transparent)]
pub(crate) struct SourceBit(pub u16);

/// A kept source as its number plus one, zero where no source reached the cell, in the narrowest
/// integer the team needs: `u8` for the bit sets' numbered layouts, `u32` for the lists'.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(transparent)]
pub(crate) struct SourceNumber<T>(pub T);

/// A kept source seen as a tie set of the layout's kind `S`: the set of that one source (the empty set,
/// or the layout's "none", where no source reached the cell).
pub(crate) trait KeptSource<S>: Region {
    /// The set holding just this source.
    fn as_set(self) -> S;
}

/// A cell's phase 2 region: its single nearest source, or none (the default value).
pub(crate) trait Region: Copy + PartialEq + Default {
    /// The region's number from 1 (0 for none), for per-region bookkeeping.
    fn number(self) -> usize;
}

impl Region for SourceBit {
    #[inline(always)]
    fn number(self) -> usize {
        (16 - self.0.leading_zeros()) as usize
    }
}

impl Region for SourceNumber<u8> {
    #[inline(always)]
    fn number(self) -> usize {
        self.0 as usize
    }
}

impl Region for SourceNumber<u32> {
    #[inline(always)]
    fn number(self) -> usize {
        self.0 as usize
    }
}

/// A set of sources as bits: bit `j` for source `j`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(transparent)]
pub(crate) struct BitSet(pub u64);

impl KeptSource<BitSet> for SourceBit {
    #[inline(always)]
    fn as_set(self) -> BitSet {
        BitSet(self.0 as u64)
    }
}

impl KeptSource<BitSet> for SourceNumber<u8> {
    #[inline(always)]
    fn as_set(self) -> BitSet {
        BitSet((1u64 << (self.0.wrapping_sub(1) & 63)) & ((self.0 != 0) as u64).wrapping_neg())
    }
}
