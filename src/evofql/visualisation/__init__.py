"""Pictures: figures, attempt frames, videos and the live view (matplotlib).

- :mod:`~evofql.visualisation.attempt_frame`: One frame of an attempt as the robot lived it:
  what it saw, how it read it, what it did;
- :mod:`~evofql.visualisation.attempt_video`: An attempt of a run as a video:
  :class:`~evofql.evaluation.replay.AttemptReplay` drawn by
  :class:`~evofql.visualisation.attempt_frame.FrameView` into a
  :class:`~evofql.visualisation.video.VideoWriter`;
- :mod:`~evofql.visualisation.flow_comparison`: The estimated and the true optical flow of one
  step side by side (like the paper's Fig. 1b, twice): each over the camera frame, with the
  region densities of eq. (3) and the regions' mean u, and the step's scores against the truth;
- :mod:`~evofql.visualisation.frames`: The frames of an attempt, as a rollout callback: each
  observation with the action taken in it;
- :mod:`~evofql.visualisation.live`: A live view of a run in progress: a PNG of the current
  attempt, refreshed every few seconds;
- :mod:`~evofql.visualisation.perception`: Pictures of the perception: the flow field over the
  camera frame with the region densities (like the paper's Fig. 1b), and the membership
  functions (Fig. 3);
- :mod:`~evofql.visualisation.reward_responses`: Reward responses of R1 (Section III.A, Figs. 5
  and 6), for any :class:`R1Settings`;
- :mod:`~evofql.visualisation.run_figures`: Pictures of a training run: trajectories over the
  map (like Fig. 8) and a learning curve;
- :mod:`~evofql.visualisation.scenario_map`: Top-down pictures of a scenario: walls, start,
  target, the sonar rays at a pose, and where a greedy descent of the distance to the target
  gets stuck (:mod:`evofql.world.scenario_checks`);
- :mod:`~evofql.visualisation.video`: Write frames to an MP4 (H.264), a WebM (VP9: what any
  Chromium plays, H.264 needing proprietary codecs) or an animated GIF, streamed through the
  ffmpeg that the ``imageio-ffmpeg`` wheel ships, so no frame is kept in memory.
"""
