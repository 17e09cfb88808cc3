//! Where a panel's texts go, in pixels: the legend in the corner its curves cross least, and each
//! limit's label beside its line where no curve, line or other text is (the first such place
//! from the left, on the side of the line away from the panel's middle first).

/// A point in the backend's pixels.
pub type Pixel = (i32, i32);

/// The size of the limit labels' font, as given to the drawing library (which writes it into
/// the SVG divided by 1.24).
pub const LABEL_FONT: f64 = 12.0;

/// Pixels between a label and its line, and between a label and the panel's edge.
const GAP: i32 = 3;

/// Pixels between the candidate places of a label along its line.
const STEP: i32 = 4;

/// Width of the columns the segments are filed under.
const COLUMN: i32 = 16;

/// A box in pixels, `x0 ≤ x1` and `y0 ≤ y1` (y grows downwards).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 <= o.x1 && o.x0 <= self.x1 && self.y0 <= o.y1 && o.y0 <= self.y1
    }

    fn within(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }

    /// Whether the segment from `a` to `b` passes through the box (Liang–Barsky clipping).
    fn crossed_by(&self, a: Pixel, b: Pixel) -> bool {
        let (x, y) = (f64::from(a.0), f64::from(a.1));
        let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
        let (mut enter, mut leave) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, x - f64::from(self.x0)),
            (dx, f64::from(self.x1) - x),
            (-dy, y - f64::from(self.y0)),
            (dy, f64::from(self.y1) - y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else if p < 0.0 {
                enter = enter.max(q / p);
            } else {
                leave = leave.min(q / p);
            }
        }
        enter <= leave
    }
}

/// The size in pixels that a label of `text` takes at [`LABEL_FONT`]: an em per line, and
/// 0.65 em per character (wider than the digits and most letters of a sans-serif font, so the
/// box holds the glyphs whatever font the viewer picks).
pub fn label_size(text: &str) -> (i32, i32) {
    let em = LABEL_FONT / 1.24;
    let width = 0.65 * em * text.chars().count() as f64;
    (width.ceil() as i32, em.ceil() as i32)
}

/// What a text must not cover: the segments of the lines drawn, filed by pixel column so that
/// a box looks only at those under it, and the boxes already taken.
pub struct Occupied {
    area: Rect,
    columns: Vec<Vec<(Pixel, Pixel)>>,
    taken: Vec<Rect>,
}

impl Occupied {
    /// Nothing drawn yet in the plotting `area`.
    pub fn new(area: Rect) -> Occupied {
        let columns = ((area.x1 - area.x0) / COLUMN + 1).max(1) as usize;
        Occupied {
            area,
            columns: vec![Vec::new(); columns],
            taken: Vec::new(),
        }
    }

    fn column(&self, x: i32) -> usize {
        ((x - self.area.x0) / COLUMN).clamp(0, self.columns.len() as i32 - 1) as usize
    }

    /// A line through `points`, in the order drawn.
    pub fn add_line(&mut self, points: impl IntoIterator<Item = Pixel>) {
        let mut last: Option<Pixel> = None;
        for p in points {
            let a = last.unwrap_or(p);
            for c in self.column(a.0.min(p.0))..=self.column(a.0.max(p.0)) {
                self.columns[c].push((a, p));
            }
            last = Some(p);
        }
    }

    /// A box no other text may cover.
    pub fn take(&mut self, r: Rect) {
        self.taken.push(r);
    }

    /// How many segments (counted once per column) and taken boxes `r` meets.
    fn hits(&self, r: &Rect) -> usize {
        let lines: usize = (self.column(r.x0)..=self.column(r.x1))
            .map(|c| {
                self.columns[c]
                    .iter()
                    .filter(|(a, b)| r.crossed_by(*a, *b))
                    .count()
            })
            .sum();
        lines + self.taken.iter().filter(|t| t.overlaps(r)).count()
    }

    /// The first of `candidates` inside the area that meets nothing, or else the one that meets
    /// least (the first of those); `None` when none fits the area.
    fn best(&self, candidates: impl IntoIterator<Item = Rect>) -> Option<Rect> {
        let mut best: Option<(usize, Rect)> = None;
        for r in candidates.into_iter().filter(|r| r.within(&self.area)) {
            let hits = self.hits(&r);
            if hits == 0 {
                return Some(r);
            }
            if best.is_none_or(|(h, _)| hits < h) {
                best = Some((hits, r));
            }
        }
        best.map(|(_, r)| r)
    }

    /// Where a label of `size` goes along one of the horizontal lines at pixel rows `rows`
    /// (the first preferred), taken; `None` when it fits nowhere in the area.
    pub fn place_label(&mut self, rows: &[i32], (w, h): (i32, i32)) -> Option<Rect> {
        let area = self.area;
        let middle = (area.y0 + area.y1) / 2;
        let candidates = rows.iter().flat_map(|&y| {
            // Above a line in the upper half first, below one in the lower half: outside the
            // band the limits enclose, where the curves within them are not.
            let above = y - GAP - h;
            let below = y + GAP;
            let sides = if y <= middle {
                [above, below]
            } else {
                [below, above]
            };
            sides.into_iter().flat_map(move |top| {
                (area.x0 + GAP..=area.x1 - GAP - w)
                    .step_by(STEP as usize)
                    .map(move |x0| Rect {
                        x0,
                        y0: top,
                        x1: x0 + w,
                        y1: top + h,
                    })
            })
        });
        let r = self.best(candidates)?;
        self.take(r);
        Some(r)
    }

    /// Which of the corner boxes `corners` (in order of preference) the legend takes: the
    /// first that no line crosses, or else the one crossed least; taken.
    pub fn place_legend(&mut self, corners: &[Rect]) -> usize {
        let best = self.best(corners.iter().copied());
        let k = best.map_or(0, |r| corners.iter().position(|c| *c == r).unwrap_or(0));
        self.take(corners[k]);
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AREA: Rect = Rect {
        x0: 0,
        y0: 0,
        x1: 200,
        y1: 100,
    };

    #[test]
    fn a_segment_crosses_a_box_only_where_it_passes_through() {
        let r = Rect {
            x0: 10,
            y0: 10,
            x1: 20,
            y1: 20,
        };
        assert!(r.crossed_by((0, 15), (30, 15)), "straight through");
        assert!(r.crossed_by((0, 0), (30, 30)), "diagonally");
        assert!(r.crossed_by((12, 12), (13, 13)), "inside");
        assert!(!r.crossed_by((0, 0), (30, 0)), "above");
        assert!(!r.crossed_by((0, 19), (19, 0)), "past the corner");
        assert!(!r.crossed_by((0, 15), (9, 15)), "short of it");
    }

    #[test]
    fn a_label_goes_where_no_line_is() {
        let mut o = Occupied::new(AREA);
        // A limit at row 20 and a curve running along just above it on the left half.
        o.add_line([(0, 20), (200, 20)]);
        o.add_line([(0, 14), (100, 14), (100, 60)]);
        let r = o.place_label(&[20], (30, 8)).unwrap();
        assert_eq!((r.y0, r.y1), (9, 17), "above the line");
        assert!(r.x0 > 100, "right of the curve: {r:?}");
        assert_eq!(o.hits(&r), 1, "taken now");
        // A second label is not placed over the first.
        let s = o.place_label(&[20], (30, 8)).unwrap();
        assert!(!s.overlaps(&r), "{s:?} over {r:?}");
    }

    #[test]
    fn a_legend_takes_the_first_corner_that_no_line_crosses() {
        let mut o = Occupied::new(AREA);
        o.add_line([(150, 0), (150, 40)]);
        let corner = |x0, y0| Rect {
            x0,
            y0,
            x1: x0 + 60,
            y1: y0 + 30,
        };
        let corners = [corner(135, 5), corner(5, 5), corner(135, 65)];
        assert_eq!(o.place_legend(&corners), 1);
    }
}
