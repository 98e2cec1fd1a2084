"""The stored ETH/UCY tracks and the two protocols of bench/real_pedestrians.py."""
import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'bench'))
import real_pedestrians as R  # noqa: E402


@pytest.fixture(scope='module')
def tracks():
    return {scene: R.load_tracks(os.path.join(R.DATA, name))[0] for scene, name in R.SCENES.items()}


def test_the_files_are_the_stored_train_splits():
    eth = np.loadtxt(os.path.join(R.DATA, 'biwi_eth_train.txt'))
    zara = np.loadtxt(os.path.join(R.DATA, 'crowds_zara01_train.txt'))
    assert eth.shape == (3666, 4) and zara.shape == (1236, 4)
    assert len(np.unique(eth[:, 1])) == 250 and len(np.unique(zara[:, 1])) == 35
    assert os.path.getsize(os.path.join(R.DATA, 'biwi_eth_train.txt')) == 83681
    assert zara[:, 0].max() == 1910.0 and np.all(np.mod(eth[:, 0], 10) == 0)


def test_tracks_are_contiguous_at_the_annotation_step(tracks):
    for scene in tracks.values():
        for frames, xy in (run for runs in scene.values() for run in runs):
            assert np.all(np.diff(frames) == R.FRAME_STEP)
            assert np.all(np.hypot(*np.diff(xy, axis=0).T) < 2.7)     # at most 2.6 m per 0.4 s in ETH


def test_window_counts_of_both_protocols(tracks):
    assert sum(len(R.standard_windows(t)) for t in tracks.values()) == 840
    assert sum(len(R.paper_windows(t)) for t in tracks.values()) == 1209


def test_the_paper_windows_resample_the_annotations_and_score_only_real_ones(tracks):
    times, history, future, scored = R.paper_windows(tracks['zara1'])[0]
    assert history.shape == (50, 2) and np.allclose(np.diff(times), 0.04)
    assert list(scored) == [9, 19, 29, 39, 49, 59, 69, 79, 89, 99]     # 0.4 s ... 4.0 s ahead
    assert future.shape == (10, 2)
    # The newest history sample is an annotation itself.
    frames, xy = tracks['zara1'][min(tracks['zara1'])][0]
    assert np.allclose(history[-1], xy[5])
