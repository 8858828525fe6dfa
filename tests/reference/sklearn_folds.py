#!/usr/bin/python3
"""The folds of tests/decode/decode_test.cpp's StratifiedFoldsAreScikitLearns: scikit-learn's
StratifiedKFold(k, shuffle=seed is not None, random_state=seed), the test fold of each trial."""
import numpy as np
from sklearn.model_selection import StratifiedKFold

CASES = [([0] * 16 + [1] * 14, 5, 0),
         ([i % 3 for i in range(30)], 5, 7),
         ([1, 0, 0, 1, 2, 2, 1, 0, 1, 1, 2, 0, 0, 1, 2, 1, 0, 2, 2, 1, 0, 0, 0], 4, 3),
         ([3, 3, 1, 1, 1, 3, 1, 3, 3, 1, 1, 3, 1, 3], 3, None),
         ([0, 1] * 20, 5, 123456789)]
for y, k, seed in CASES:
    fold = np.empty(len(y), int)
    cv = StratifiedKFold(k, shuffle=seed is not None, random_state=seed)
    for i, (_, test) in enumerate(cv.split(np.zeros(len(y)), y)):
        fold[test] = i
    print(y, k, seed, list(fold))
