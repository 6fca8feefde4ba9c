import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import pdist

from sos_mj.planning.clusters import cluster_particles, largest_cluster, n_clusters


def test_two_well_separated_blobs_give_two_clusters():
    rng = np.random.default_rng(0)
    left = rng.normal([0.0, 0.0], 0.05, size=(30, 2))
    right = rng.normal([3.0, 1.0], 0.05, size=(12, 2))
    labels = cluster_particles(np.concatenate([left, right]), delta_c=0.5)
    assert n_clusters(labels) == 2
    assert len(set(labels[:30])) == 1 and len(set(labels[30:])) == 1
    assert largest_cluster(labels) == labels[0]


@pytest.mark.parametrize("seed", range(5))
def test_every_within_cluster_pair_is_closer_than_delta_c(seed):
    rng = np.random.default_rng(seed)
    points = rng.uniform(0.0, 3.0, size=(80, 2))
    delta_c = 0.7
    labels = cluster_particles(points, delta_c)
    dist = np.linalg.norm(points[:, None] - points[None], axis=-1)
    same = labels[:, None] == labels[None]
    assert (dist[same] < delta_c).all()
    assert 1 < n_clusters(labels) < len(points)  # a real partition, not a trivial one


def test_pair_exactly_delta_c_apart_is_split():
    # Eq. 11 is strict: distance == δ_c is not "within" the cluster.
    labels = cluster_particles(np.array([[0.0, 0.0], [0.5, 0.0]]), delta_c=0.5)
    assert n_clusters(labels) == 2
    labels = cluster_particles(np.array([[0.0, 0.0], [0.4999, 0.0]]), delta_c=0.5)
    assert n_clusters(labels) == 1


def test_complete_linkage_does_not_chain():
    # Neighbours are 0.4 apart, but the ends are 1.2 apart: single linkage (or
    # dbscan) would chain them into one cluster, eq. 11 must not.
    chain = np.array([[0.0, 0.0], [0.4, 0.0], [0.8, 0.0], [1.2, 0.0]])
    labels = cluster_particles(chain, delta_c=0.5)
    assert n_clusters(labels) >= 2


def test_one_particle_is_one_cluster_and_none_is_zero():
    assert cluster_particles(np.array([[1.0, 2.0]]), 0.3).tolist() == [0]
    assert n_clusters(cluster_particles(np.empty((0, 2)), 0.3)) == 0


def test_labels_numbered_by_first_appearance():
    points = np.array([[5.0, 5.0], [0.0, 0.0], [5.1, 5.0], [0.1, 0.0], [9.0, 0.0]])
    assert cluster_particles(points, 1.0).tolist() == [0, 1, 0, 1, 2]


def test_largest_cluster_breaks_ties_on_lowest_label():
    assert largest_cluster(np.array([2, 1, 2, 1, 0])) == 1
    assert largest_cluster(np.array([3, 3, 0, 3])) == 3


def _by_linkage(points: np.ndarray, delta_c: float) -> np.ndarray:
    """The labels of the full dendrogram cut, without the one-cluster shortcut."""
    tree = linkage(pdist(points), method="complete")  # what linkage does to observations
    raw = fcluster(tree, np.nextafter(delta_c, 0.0), "distance")
    _, first, inverse = np.unique(raw, return_index=True, return_inverse=True)
    return np.argsort(np.argsort(first))[inverse]


@settings(max_examples=300, deadline=None)
@given(
    points=arrays(np.float64, st.tuples(st.integers(2, 40), st.just(2)), elements=st.floats(-2, 2)),
    delta_c=st.floats(0.01, 6.0),
)
def test_labels_are_those_of_the_full_dendrogram_cut(points, delta_c):
    # narrow swarms skip the dendrogram; the labels must not tell
    np.testing.assert_array_equal(cluster_particles(points, delta_c), _by_linkage(points, delta_c))


def test_a_swarm_exactly_delta_c_wide_takes_the_dendrogram():
    points = np.array([[0.0, 0.0], [0.25, 0.0], [0.5, 0.0]])
    assert n_clusters(cluster_particles(points, 0.5)) == 2
    assert n_clusters(cluster_particles(points, np.nextafter(0.5, 1.0))) == 1
