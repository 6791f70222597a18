//! The tag36h11 family: bit patterns of the printable tags, from the AprilTag library itself.

use crate::error::{Result, TagsError};
use apriltag_sys as sys;

/// Number of cells along one side of a rendered tag36h11 tag, white quiet border included.
pub const TOTAL_CELLS: usize = 10;
/// Number of cells along one side of the black square (its outer edge is the tag size).
pub const BLACK_CELLS: usize = 8;
/// Largest id of tag36h11.
pub const MAX_ID: u32 = 586;

/// The cell pattern of one tag: `TOTAL_CELLS` x `TOTAL_CELLS`, row 0 at the top of the
/// upright tag, `true` = black. The outer ring is the white quiet border; the black square
/// (edge = tag size) spans cells 1..=8.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TagPattern {
    /// The tag id.
    pub id: u32,
    /// `cells[row][col]`, `true` for black.
    pub cells: [[bool; TOTAL_CELLS]; TOTAL_CELLS],
}

struct Family(*mut sys::apriltag_family_t);

impl Drop for Family {
    fn drop(&mut self) {
        // SAFETY: the pointer came from tag36h11_create and is destroyed once.
        unsafe { sys::tag36h11_destroy(self.0) }
    }
}

/// The pattern of tag36h11 tag `id`, as `apriltag_to_image` of the library draws it.
pub fn tag36h11_pattern(id: u32) -> Result<TagPattern> {
    // SAFETY: tag36h11_create returns a static-data family or null.
    let fam = Family(unsafe { sys::tag36h11_create() });
    if fam.0.is_null() {
        return Err(TagsError::AprilTag(
            "tag36h11_create() returned null".into(),
        ));
    }
    // SAFETY: fam.0 is a valid family.
    let (ncodes, total) = unsafe { ((*fam.0).ncodes, (*fam.0).total_width) };
    if id >= ncodes {
        return Err(TagsError::BadTagId {
            id,
            max: ncodes.saturating_sub(1),
        });
    }
    if total as usize != TOTAL_CELLS {
        return Err(TagsError::AprilTag(format!(
            "tag36h11 total width is {total}, expected {TOTAL_CELLS}"
        )));
    }
    let idx = i32::try_from(id).map_err(|_| TagsError::BadTagId { id, max: MAX_ID })?;
    // SAFETY: id < ncodes was checked; the returned image is owned and freed below.
    let im = unsafe { sys::apriltag_to_image(fam.0, idx) };
    if im.is_null() {
        return Err(TagsError::AprilTag(
            "apriltag_to_image() returned null".into(),
        ));
    }
    let mut cells = [[false; TOTAL_CELLS]; TOTAL_CELLS];
    // SAFETY: im is a valid TOTAL_CELLS x TOTAL_CELLS image with `stride` bytes per row.
    unsafe {
        let stride = (*im).stride as usize;
        let w = (*im).width as usize;
        let h = (*im).height as usize;
        if w == TOTAL_CELLS && h == TOTAL_CELLS {
            for (r, row) in cells.iter_mut().enumerate() {
                for (c, cell) in row.iter_mut().enumerate() {
                    *cell = *(*im).buf.add(r * stride + c) < 128;
                }
            }
        }
        sys::image_u8_destroy(im);
        if w != TOTAL_CELLS || h != TOTAL_CELLS {
            return Err(TagsError::AprilTag(format!(
                "apriltag_to_image gave {w}x{h}, expected {TOTAL_CELLS}x{TOTAL_CELLS}"
            )));
        }
    }
    Ok(TagPattern { id, cells })
}

/// Parse an id list such as `0-5`, `3`, `0-2,7,9-10` into sorted unique ids.
pub fn parse_id_list(text: &str) -> Result<Vec<u32>> {
    let bad = |reason: String| TagsError::BadIdList {
        text: text.to_string(),
        reason,
    };
    let mut ids = std::collections::BTreeSet::new();
    for part in text.split(',') {
        let part = part.trim();
        if part.is_empty() {
            return Err(bad("empty item".into()));
        }
        let num = |s: &str| -> Result<u32> {
            s.trim()
                .parse::<u32>()
                .map_err(|_| bad(format!("'{s}' is not a non-negative integer")))
        };
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (num(a)?, num(b)?),
            None => {
                let a = num(part)?;
                (a, a)
            }
        };
        if a > b {
            return Err(bad(format!("range {a}-{b} is decreasing")));
        }
        if b > MAX_ID {
            return Err(TagsError::BadTagId { id: b, max: MAX_ID });
        }
        ids.extend(a..=b);
    }
    Ok(ids.into_iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_has_white_ring_and_black_border() {
        let p = tag36h11_pattern(0).unwrap();
        for i in 0..TOTAL_CELLS {
            assert!(!p.cells[0][i] && !p.cells[9][i] && !p.cells[i][0] && !p.cells[i][9]);
        }
        for i in 1..9 {
            assert!(p.cells[1][i] && p.cells[8][i] && p.cells[i][1] && p.cells[i][8]);
        }
        assert_ne!(p, tag36h11_pattern(1).unwrap());
    }

    #[test]
    fn ids_out_of_range_and_lists() {
        assert_eq!(
            tag36h11_pattern(587).unwrap_err().to_string(),
            "tag id 587 is not in tag36h11 (valid ids: 0-586)"
        );
        assert_eq!(parse_id_list("0-3,7, 2").unwrap(), vec![0, 1, 2, 3, 7]);
        assert_eq!(
            parse_id_list("5-2").unwrap_err().to_string(),
            "bad tag id list '5-2': range 5-2 is decreasing"
        );
        assert!(parse_id_list("a").is_err());
        assert!(parse_id_list("0-600").is_err());
    }
}
