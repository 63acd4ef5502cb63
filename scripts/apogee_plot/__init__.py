"""Pictures of apogee's outputs: scripts/plot (any output, any format) and scripts/plot_figures.py
(the README's figures) draw through these modules.

  read.py        which output a file holds and its contents in one shape per kind, any format
  spec.py        what the pictures take from the spec: description, limits, motor, gravity
  names.py       the words on the pictures: strategies, spec leaves with their units, values
  style.py       one look for every picture and the deterministic, atomic save
  simulate.py    a flight against time (and its summary)
  optimize.py    the apogee against one or two swept leaves (and the size's values)
  dispersion.py  histograms of the apogee with the percentiles
  curve.py       the apogee against phi (the paper's Figs. 2 and 4)
  cli.py         scripts/plot's command line

Only Debian's python3-matplotlib is needed (scripts/setup --with-plots).
"""
