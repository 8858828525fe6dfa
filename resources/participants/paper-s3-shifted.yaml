# The paper's S3 (paper-s3.yaml) with the cap put on anew each day (issue 31, item 4): from session
# 2 on the montage sits 1 cm (6°) elsewhere on the head, the channels' gains differ by about 15 %
# (contact and impedance) and the background's level by about 20 % per site. To rehearse session-
# to-session transfer: a classifier of session 1 meets the same brain through a different mixing.
name: paper-s3-shifted
extends: paper-s3
shift: {cap_deg: 6, gain_sd: 0.15, background_sd: 0.2}
