import numpy as np
import pytest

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
