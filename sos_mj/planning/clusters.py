"""Clusters of virtual particles (paper Sec. V-D, eq. 10–11).

Eq. 11 asks that every two particles of a cluster be closer than δ_c, i.e.
each cluster's diameter is below δ_c. Complete-linkage hierarchical clustering
merges two groups only when *all* cross pairs are within the merge height, so
cutting its dendrogram just below δ_c yields clusters that satisfy eq. 11
exactly. (It is a greedy partition: the fewest clusters meeting eq. 11 is a
clique-cover problem, NP-hard in general, and not what is needed here: more
than one cluster means the particles have split at a fork.) The paper calls its
method "similar to dbscan"; eq. 11, not dbscan's chaining, is what is followed.
"""

from __future__ import annotations

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import pdist


def cluster_particles(positions: np.ndarray, delta_c: float) -> np.ndarray:
    """Labels (n,) int in 0..k-1 for particle positions (n, d) m.

    Within each cluster every pairwise distance is strictly below
    ``delta_c`` (δ_c, m). Labels are numbered by first appearance in
    ``positions``.
    """
    positions = np.asarray(positions, dtype=float)
    if not delta_c > 0.0:
        raise ValueError(f"delta_c must be positive, got {delta_c}")
    n = len(positions)
    if n <= 1:
        return np.zeros(n, dtype=np.int64)
    distances = pdist(positions)
    # complete linkage's last merge lies at the largest of these very distances, so a
    # swarm narrower than δ_c is one cluster: most calls, at a fifteenth of the cost
    if distances.max() < delta_c:
        return np.zeros(n, dtype=np.int64)
    tree = linkage(distances, method="complete")
    # fcluster keeps merges of height <= t; eq. 11 is strict, so cut at the
    # largest float below δ_c.
    raw = fcluster(tree, t=np.nextafter(delta_c, 0.0), criterion="distance")
    _, first_index, inverse = np.unique(raw, return_index=True, return_inverse=True)
    order = np.argsort(np.argsort(first_index))
    return order[inverse].astype(np.int64)


def n_clusters(labels: np.ndarray) -> int:
    """N_P, the number of distinct clusters in ``labels`` (n,)."""
    return int(np.unique(np.asarray(labels)).size)


def largest_cluster(labels: np.ndarray) -> int:
    """Label of the most populous cluster; the lowest such label on ties."""
    labels = np.asarray(labels)
    if labels.size == 0:
        raise ValueError("no particles")
    values, counts = np.unique(labels, return_counts=True)
    return int(values[np.argmax(counts)])
