//! Surface normals and curvature from the `k` nearest neighbours (PCL's
//! `NormalEstimation`): PCA of the neighbourhood's covariance; the normal is the
//! eigenvector of the smallest eigenvalue λ0, curvature λ0 / (λ0 + λ1 + λ2).

use crate::neighbours::Neighbours;
use crate::ransac::{covariance_eigen, vector};
use nalgebra::Vector3;

pub struct Surface {
    /// Unit normals (sign arbitrary: comparisons use |cos|).
    pub normals: Vec<[f32; 3]>,
    /// In [0, 1/3]; 0 on a perfect plane, 0 also for a lone point.
    pub curvature: Vec<f32>,
    /// `k` neighbour indices per point (itself first), flattened: point i's are
    /// `knn[i * k .. (i + 1) * k]`; fewer than k points in all gives k = n.
    pub knn: Vec<u32>,
    pub k: usize,
}

impl Surface {
    pub fn neighbours_of(&self, i: usize) -> &[u32] {
        &self.knn[i * self.k..(i + 1) * self.k]
    }
}

/// Normal and curvature of one neighbourhood (f64: centred sums of f32 coordinates).
fn pca(xyz: &[[f32; 3]], members: &[u32]) -> ([f32; 3], f32) {
    let points: Vec<Vector3<f64>> = members.iter().map(|&j| vector(&xyz[j as usize])).collect();
    let (eigen, _) = covariance_eigen(&points);
    let smallest = eigen.eigenvalues.imin();
    let normal = eigen.eigenvectors.column(smallest);
    // Rounding can leave a tiny negative eigenvalue on a perfect plane.
    let values = eigen.eigenvalues.map(|v| v.max(0.0));
    let total = values.sum();
    let curvature = if total > 0.0 {
        values[smallest] / total
    } else {
        0.0
    };
    (
        [normal.x as f32, normal.y as f32, normal.z as f32],
        curvature as f32,
    )
}

pub fn estimate(xyz: &[[f32; 3]], k: usize) -> Surface {
    let k = k.min(xyz.len());
    let neighbours = Neighbours::new(xyz);
    let mut knn = Vec::with_capacity(xyz.len() * k);
    let mut normals = Vec::with_capacity(xyz.len());
    let mut curvature = Vec::with_capacity(xyz.len());
    for i in 0..xyz.len() {
        let start = knn.len();
        knn.extend(neighbours.nearest(i, k).into_iter().map(|j| j as u32));
        let (normal, c) = pca(xyz, &knn[start..]);
        normals.push(normal);
        curvature.push(c);
    }
    Surface {
        normals,
        curvature,
        knn,
        k,
    }
}
