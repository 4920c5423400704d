"""The observations of other learners: flow features and the downsampled gray image."""

import numpy as np
import pytest

from evofql.environment.features import downsampled_gray, flow_feature_vector


def test_flow_feature_vector_is_the_densities_then_the_central_sonars_over_the_range():
    sonar = np.full(16, 0.9)
    sonar[2:6] = [0.25, 5.0, 1.0, 0.5]  # sonars 2..5 are the central ones
    features = flow_feature_vector(np.array([0.0, 1.0, 0.5]), sonar)
    assert features.dtype == np.float32
    # 0.25 m of a 1 m range; 5 m is beyond the range: 1.
    np.testing.assert_allclose(features, [0.0, 1.0, 0.5, 0.25, 1.0, 1.0, 0.5])


def test_downsampled_gray_is_the_rounded_block_mean_of_bt601_gray():
    image = np.zeros((4, 4, 3), np.uint8)
    image[:2, :2] = (255, 0, 0)   # gray 0.299 * 255 = 76.245
    image[:2, 2:] = (0, 0, 100)   # 11.4
    image[2:, :2, 1] = [[10, 20], [30, 41]]  # 0.587 * mean 25.25 = 14.82
    small = downsampled_gray(image, 2)
    assert small.shape == (1, 2, 2) and small.dtype == np.uint8
    np.testing.assert_array_equal(small[0], [[76, 11], [15, 0]])


def test_downsampled_gray_refuses_a_size_that_does_not_divide_the_frame():
    with pytest.raises(ValueError, match="image size 3 must divide"):
        downsampled_gray(np.zeros((4, 4, 3), np.uint8), 3)
