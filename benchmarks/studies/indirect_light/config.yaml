# Study: the indirect Cornell box with its reversed light at the original box's height
# (y = 0.98; as built 0.75), everything else as built, at the default budget's counts.
# study.py (beside this file) writes that scene into the run's own working directory,
# results/studies/indirect_light/ (scenes/cornell-indirect/scene.xml there), and runs the
# pipeline in it with this overlay, so that the default run's results stay apart; the
# overlay only narrows the run to the one scene (its convergence and film-study figures
# on it, so that the configuration keeps a scene for each), and the run builds only the
# tables the claims read: Fig. 4's and Fig. 8's, and the claims' quantities.
scenes: [cornell-indirect]
figures: {fig11: {shows: convergence, scene: cornell-indirect}}
film_study: {scenes: [cornell-indirect]}
