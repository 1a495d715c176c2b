"""evaluation: offline evaluation of the estimator and detector against the simulator's truth
(docs/detection.md §9.2).

- ``batch``: ``run_batch``, ``run_one``, ``make_tasks``, ``RunTask``, ``scenario_with_seed``
  (scenarios × seeds through the offline engine).
- ``detection``: ``score_run``, ``aggregate``, ``markdown_report``, ``match_patches``
  (event and window metrics).
- ``braking``: ``braking_scores``, ``aggregate_braking``, ``braking_markdown`` (the braking
  measures of runs with a speed profile).
- ``force_accuracy``: ``evaluate``, ``evaluate_scenario``, ``markdown_table``, ``plot_run``
  (creep-force accuracy per segment).
"""
