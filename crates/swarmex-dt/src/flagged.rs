//! Finding the few flagged cells of a whole-grid pass.

/// Calls `f` with the index of every nonzero byte of `flags`, in ascending order, looking at eight
/// bytes at a time: for passes that first compute a flag per cell over parallel slices (which the
/// compiler vectorises) and then visit the few flagged cells.
pub(crate) fn for_each_flagged(flags: &[u8], mut f: impl FnMut(usize)) {
    let mut eights = flags.chunks_exact(8);
    for (chunk, eight) in eights.by_ref().enumerate() {
        let mut bits = u64::from_le_bytes(eight.try_into().expect("eight flags"));
        while bits != 0 {
            f(chunk * 8 + bits.trailing_zeros() as usize / 8);
            // Clear the lowest nonzero byte.
            bits &= !(0xff << (bits.trailing_zeros() / 8 * 8));
        }
    }
    let tail = flags.len() - eights.remainder().len();
    for (i, &flag) in eights.remainder().iter().enumerate() {
        if flag != 0 {
            f(tail + i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn for_each_flagged_lists_every_nonzero_byte_in_order() {
        for len in [0, 1, 7, 8, 9, 23, 64] {
            let flags: Vec<u8> = (0..len).map(|i| [0, 1, 0, 0, 7, 0, 255][i % 7]).collect();
            let mut seen = Vec::new();
            for_each_flagged(&flags, |i| seen.push(i));
            let expected: Vec<usize> = (0..len).filter(|&i| flags[i] != 0).collect();
            assert_eq!(seen, expected, "{len} flags");
        }
    }
}
