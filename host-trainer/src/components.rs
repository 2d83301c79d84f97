//! Finding the mixture components of a scene's free space from its training data, in any
//! number of joints (no grids): connected pieces of a neighbourhood graph, k-means on
//! `(sin, cos)`, or pieces first and k-means inside each.
//!
//! Every distance is the torus distance (each angle difference wrapped into `[-pi, pi)`), every
//! random draw comes from the caller's [`Prng`], and every loop runs in a fixed order, so a seed
//! gives the same components on every run.

use armflow_core::angle;
use armflow_core::rng::Prng;
use rand_core::Rng;

/// How the components are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Connected pieces of the k-nearest-neighbour graph of a subsample, each one component
    /// (the count is then whatever the scene has, at most the requested `K`).
    Pieces,
    /// k-means with `K` centres on the `(sin q, cos q)` embedding of all the data.
    Kmeans,
    /// Connected pieces, then k-means inside each with centres shared out by the pieces'
    /// sizes, so that no component straddles two pieces and there are exactly `K`.
    PiecesKmeans,
    /// The measured default: one component per connected piece when the graph shows 2 to `K`
    /// of them, else k-means with [`AUTO_KMEANS`] centres (capped by `K`).
    Auto,
}

/// Centres [`Method::Auto`] gives k-means when the free space is one piece (or too many).
pub const AUTO_KMEANS: usize = 16;

impl Method {
    /// Every method, in the order the CLI lists them.
    pub const ALL: [Self; 4] = [Self::Auto, Self::Pieces, Self::Kmeans, Self::PiecesKmeans];

    /// The name on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Pieces => "pieces",
            Self::Kmeans => "kmeans",
            Self::PiecesKmeans => "pieces+kmeans",
            Self::Auto => "auto",
        }
    }

    /// The method for a command-line name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Points of the subsample the neighbourhood graph is built on.
pub const GRAPH_POINTS: usize = 4000;
/// Neighbours per point in the graph.
pub const GRAPH_NEIGHBOURS: usize = 10;
/// A piece of fewer graph points than this is noise at the graph's resolution: it joins the
/// piece of its nearest point outside it.
pub const MIN_PIECE_POINTS: usize = 12;
/// Smallest noise scale a component may get (radians): a narrow piece still starts from a
/// spread of points.
pub const MIN_SCALE: f32 = 0.02;

/// The components found: a label per configuration and the table the sampler starts from.
#[derive(Clone, Debug, PartialEq)]
pub struct Partition {
    /// Number of components `K`.
    pub k: usize,
    /// The component of each configuration, in data order.
    pub labels: Vec<u32>,
    /// Each component's share of the data (sums to 1).
    pub weights: Vec<f32>,
    /// Each component's circular mean, `K x D`, in `[-pi, pi]`.
    pub means: Vec<f32>,
    /// Each component's per-joint spread (the root-mean-square wrapped distance from the mean,
    /// at least [`MIN_SCALE`]), `K x D`.
    pub scales: Vec<f32>,
    /// Connected pieces the graph showed (1 for [`Method::Kmeans`], which builds none).
    pub pieces: usize,
}

/// Squared torus distance between two configurations.
fn torus_sq(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| {
            let d = angle::diff(x, y);
            d * d
        })
        .sum()
}

/// A uniform index below `n` (multiply-shift on 32 random bits).
fn index(rng: &mut Prng, n: usize) -> usize {
    ((u64::from(rng.next_u32()) * n as u64) >> 32) as usize
}

/// Union-find with path halving.
struct Sets(Vec<usize>);

impl Sets {
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.0[hi] = lo;
        }
    }
}

/// For each row of `queries`, the index of its nearest row of `points` (torus distance),
/// skipping `skip(i, j)` pairs; work shared over the machine's cores.
fn nearest_of(
    queries: &[f32],
    points: &[f32],
    d: usize,
    want: usize,
    skip: &(dyn Fn(usize, usize) -> bool + Sync),
) -> Vec<Vec<usize>> {
    let n = queries.len() / d;
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(1, 16);
    let per = n.div_ceil(threads).max(1);
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); n];
    std::thread::scope(|scope| {
        for (c, chunk) in out.chunks_mut(per).enumerate() {
            scope.spawn(move || {
                let mut best: Vec<(f32, usize)> = Vec::with_capacity(want + 1);
                for (r, slot) in chunk.iter_mut().enumerate() {
                    let i = c * per + r;
                    let q = &queries[i * d..(i + 1) * d];
                    best.clear();
                    for (j, p) in points.chunks_exact(d).enumerate() {
                        if skip(i, j) {
                            continue;
                        }
                        let dist = torus_sq(q, p);
                        if best.len() < want || dist < best[best.len() - 1].0 {
                            let at = best.partition_point(|b| b.0 <= dist);
                            best.insert(at, (dist, j));
                            best.truncate(want);
                        }
                    }
                    *slot = best.iter().map(|b| b.1).collect();
                }
            });
        }
    });
    out
}

/// The connected pieces of `data` (flat, `d` angles per row): a piece label per row, pieces
/// numbered by size (largest first), and their count.
pub fn connected_pieces(data: &[f32], d: usize) -> (Vec<u32>, usize) {
    let n = data.len() / d;
    let m = n.min(GRAPH_POINTS);
    // The data are independent draws, so the first `m` rows are a uniform subsample.
    let graph = &data[..m * d];
    let neighbours = nearest_of(graph, graph, d, GRAPH_NEIGHBOURS, &|i, j| i == j);
    let mut sets = Sets((0..m).collect());
    for (i, ns) in neighbours.iter().enumerate() {
        for &j in ns {
            sets.union(i, j);
        }
    }
    let mut root: Vec<usize> = (0..m).map(|i| sets.find(i)).collect();
    // Pieces too small to be more than noise join the piece of their nearest outside point.
    loop {
        let mut size = vec![0usize; m];
        for &r in &root {
            size[r] += 1;
        }
        let Some(small) = (0..m).find(|&i| root[i] == i && size[i] < MIN_PIECE_POINTS) else {
            break;
        };
        if size[small] == m {
            break;
        }
        let mut best = (f32::INFINITY, small);
        for i in (0..m).filter(|&i| root[i] == small) {
            for j in (0..m).filter(|&j| root[j] != small) {
                let dist = torus_sq(&graph[i * d..(i + 1) * d], &graph[j * d..(j + 1) * d]);
                if dist < best.0 {
                    best = (dist, j);
                }
            }
        }
        let target = root[best.1];
        for r in &mut root {
            if *r == small {
                *r = target;
            }
        }
    }
    // Number the pieces by size, largest first (ties by first appearance).
    let mut roots: Vec<usize> = Vec::new();
    for &r in &root {
        if !roots.contains(&r) {
            roots.push(r);
        }
    }
    let count = |r: usize| root.iter().filter(|&&x| x == r).count();
    roots.sort_by_key(|&r| std::cmp::Reverse(count(r)));
    let number = |r: usize| roots.iter().position(|&x| x == r).unwrap_or(0) as u32;
    let graph_labels: Vec<u32> = root.iter().map(|&r| number(r)).collect();
    // Every row takes the piece of its nearest graph point (itself, for the graph's rows).
    let mut labels = graph_labels.clone();
    if n > m {
        let rest = nearest_of(&data[m * d..], graph, d, 1, &|_, _| false);
        labels.extend(rest.iter().map(|ns| graph_labels[ns[0]]));
    }
    (labels, roots.len())
}

/// The `(sin, cos)` embedding of a configuration, `2D` values: the network's own features.
fn embed(q: &[f32], out: &mut [f32]) {
    armflow_core::Features::Periodic.write(q, out);
}

/// k-means with `k` centres on the `(sin, cos)` embedding of the rows `rows` of `data`:
/// k-means++ seeding from `rng`, then Lloyd's iterations until no label changes (at most 100).
/// Returns a label below `k` per row of `rows`.
pub fn kmeans(data: &[f32], d: usize, rows: &[usize], k: usize, rng: &mut Prng) -> Vec<u32> {
    let n = rows.len();
    if k <= 1 || n <= k {
        return (0..n).map(|i| if k <= 1 { 0 } else { i as u32 }).collect();
    }
    let e = 2 * d;
    let mut points = vec![0.0f32; n * e];
    for (i, &r) in rows.iter().enumerate() {
        embed(&data[r * d..(r + 1) * d], &mut points[i * e..(i + 1) * e]);
    }
    let sq =
        |a: &[f32], b: &[f32]| -> f32 { a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum() };
    let mut centres = Vec::with_capacity(k * e);
    centres.extend_from_slice(&points[index(rng, n) * e..][..e]);
    let mut nearest: Vec<f32> = points
        .chunks_exact(e)
        .map(|p| sq(p, &centres[..e]))
        .collect();
    while centres.len() < k * e {
        let total: f64 = nearest.iter().map(|&v| f64::from(v)).sum();
        let mut u = f64::from(armflow_core::rng::uniform01(rng)) * total;
        let mut pick = n - 1;
        for (i, &v) in nearest.iter().enumerate() {
            u -= f64::from(v);
            if u < 0.0 {
                pick = i;
                break;
            }
        }
        let c = points[pick * e..(pick + 1) * e].to_vec();
        for (v, p) in nearest.iter_mut().zip(points.chunks_exact(e)) {
            *v = v.min(sq(p, &c));
        }
        centres.extend(c);
    }
    let mut labels = vec![u32::MAX; n];
    for _ in 0..100 {
        let mut changed = false;
        for (l, p) in labels.iter_mut().zip(points.chunks_exact(e)) {
            let best = centres
                .chunks_exact(e)
                .map(|c| sq(p, c))
                .enumerate()
                .fold(
                    (0, f32::INFINITY),
                    |b, (j, v)| if v < b.1 { (j, v) } else { b },
                )
                .0 as u32;
            changed |= *l != best;
            *l = best;
        }
        if !changed {
            break;
        }
        let mut sums = vec![0.0f64; k * e];
        let mut counts = vec![0usize; k];
        for (&l, p) in labels.iter().zip(points.chunks_exact(e)) {
            counts[l as usize] += 1;
            for (s, &v) in sums[l as usize * e..][..e].iter_mut().zip(p) {
                *s += f64::from(v);
            }
        }
        for j in 0..k {
            if counts[j] > 0 {
                for (c, s) in centres[j * e..][..e].iter_mut().zip(&sums[j * e..][..e]) {
                    *c = (*s / counts[j] as f64) as f32;
                }
            }
        }
    }
    labels
}

/// Shares `k` centres out over pieces of the given sizes in proportion (largest remainders),
/// at least one each; `None` when there are more pieces than centres.
pub fn apportion(sizes: &[usize], k: usize) -> Option<Vec<usize>> {
    let p = sizes.len();
    if p > k {
        return None;
    }
    let total: usize = sizes.iter().sum();
    let spare = k - p;
    let exact: Vec<f64> = sizes
        .iter()
        .map(|&s| spare as f64 * s as f64 / total.max(1) as f64)
        .collect();
    let mut share: Vec<usize> = exact.iter().map(|&x| 1 + x.floor() as usize).collect();
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (exact[a] - exact[a].floor(), exact[b] - exact[b].floor());
        rb.total_cmp(&ra).then(a.cmp(&b))
    });
    let mut left = k - share.iter().sum::<usize>();
    for &i in order.iter().cycle().take(p * k) {
        if left == 0 {
            break;
        }
        share[i] += 1;
        left -= 1;
    }
    Some(share)
}

/// Finds `k` components (or fewer, for [`Method::Pieces`]) of `data` (flat, `d` angles per
/// row) and fits their table.
///
/// # Example
/// ```
/// use armflow_core::rng::{Prng, SeedableRng};
/// use armflow_trainer::components::{find, Method};
/// // Two arcs on the circle, far apart: two pieces.
/// let data: Vec<f32> = (0..400)
///     .map(|i| {
///         let u = (i / 2) as f32 / 200.0;
///         if i % 2 == 0 { 0.5 * u } else { 2.5 + 0.5 * u }
///     })
///     .collect();
/// let p = find(&data, 1, 4, Method::Pieces, &mut Prng::seed_from_u64(1));
/// assert_eq!((p.k, p.pieces), (2, 2));
/// assert!((p.weights[0] - 0.5).abs() < 1e-6);
/// ```
pub fn find(data: &[f32], d: usize, k: usize, method: Method, rng: &mut Prng) -> Partition {
    let n = data.len() / d;
    let k = k.max(1);
    let all: Vec<usize> = (0..n).collect();
    let (labels, pieces) = match method {
        Method::Kmeans => (kmeans(data, d, &all, k, rng), 1),
        Method::Auto => {
            let (pieces_of, count) = connected_pieces(data, d);
            if (2..=k).contains(&count) {
                (pieces_of, count)
            } else {
                (kmeans(data, d, &all, AUTO_KMEANS.min(k), rng), count)
            }
        }
        Method::Pieces | Method::PiecesKmeans => {
            let (pieces_of, count) = connected_pieces(data, d);
            let mut sizes = vec![0usize; count];
            for &l in &pieces_of {
                sizes[l as usize] += 1;
            }
            match (method, apportion(&sizes, k)) {
                // More pieces than components: k-means over everything instead.
                (_, None) => (kmeans(data, d, &all, k, rng), count),
                (Method::Pieces, Some(_)) => (pieces_of, count),
                (_, Some(share)) => {
                    let mut labels = vec![0u32; n];
                    let mut next = 0u32;
                    for (piece, &centres) in share.iter().enumerate() {
                        let rows: Vec<usize> =
                            (0..n).filter(|&i| pieces_of[i] as usize == piece).collect();
                        let inner = kmeans(data, d, &rows, centres, rng);
                        for (&r, &l) in rows.iter().zip(&inner) {
                            labels[r] = next + l;
                        }
                        next += centres as u32;
                    }
                    (labels, count)
                }
            }
        }
    };
    fit(data, d, labels, pieces)
}

/// The table of a labelling: shares, circular means and spreads; empty components are dropped
/// and the labels renumbered densely.
pub fn fit(data: &[f32], d: usize, labels: Vec<u32>, pieces: usize) -> Partition {
    fit_on(data, d, labels, pieces, &vec![true; d])
}

/// As [`fit`], with the joints `periodic` marks on the circle and the others (limited joints'
/// latents) on the line: a plain mean (held inside [-pi, pi], where a component table's centres
/// must lie) and standard deviation.
pub fn fit_on(
    data: &[f32],
    d: usize,
    mut labels: Vec<u32>,
    pieces: usize,
    periodic: &[bool],
) -> Partition {
    let n = labels.len();
    let kmax = labels.iter().map(|&l| l as usize + 1).max().unwrap_or(1);
    let mut counts = vec![0usize; kmax];
    for &l in &labels {
        counts[l as usize] += 1;
    }
    let renumber: Vec<u32> = counts
        .iter()
        .scan(0u32, |next, &c| {
            let id = *next;
            if c > 0 {
                *next += 1;
            }
            Some(id)
        })
        .collect();
    for l in &mut labels {
        *l = renumber[*l as usize];
    }
    let k = counts.iter().filter(|&&c| c > 0).count().max(1);
    let mut sums = vec![(0.0f64, 0.0f64); k * d];
    // The sizes of the components that remain, in their new order.
    let count: Vec<usize> = counts.iter().copied().filter(|&c| c > 0).collect();
    // Periodic joints sum (sin, cos); the others sum (value, 1).
    for (i, &l) in labels.iter().enumerate() {
        for j in 0..d {
            let a = f64::from(data[i * d + j]);
            let s = &mut sums[l as usize * d + j];
            if periodic[j] {
                s.0 += a.sin();
                s.1 += a.cos();
            } else {
                s.0 += a;
                s.1 += 1.0;
            }
        }
    }
    let means: Vec<f32> = sums
        .iter()
        .enumerate()
        .map(|(i, &(s, c))| {
            if periodic[i % d] {
                angle::wrap(s.atan2(c) as f32)
            } else {
                ((s / c.max(1.0)) as f32).clamp(-std::f32::consts::PI, std::f32::consts::PI)
            }
        })
        .collect();
    let mut spread = vec![0.0f64; k * d];
    for (i, &l) in labels.iter().enumerate() {
        for j in 0..d {
            let m = means[l as usize * d + j];
            let dev = f64::from(crate::train::joint_diff(m, data[i * d + j], periodic[j]));
            spread[l as usize * d + j] += dev * dev;
        }
    }
    let scales: Vec<f32> = spread
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            ((s / count.get(i / d).copied().unwrap_or(0).max(1) as f64).sqrt() as f32)
                .max(MIN_SCALE)
        })
        .collect();
    let mut weights: Vec<f32> = count.iter().map(|&c| c as f32 / n.max(1) as f32).collect();
    // Put the rounding on the largest weight so the f32 sum is 1 to within an ulp or two.
    let rest: f32 = weights.iter().skip(1).sum();
    if let Some(w0) = weights.first_mut() {
        *w0 = (1.0 - rest).max(0.0);
    }
    Partition {
        k,
        labels,
        weights,
        means,
        scales,
        pieces,
    }
}
