"""Pictures of apogee's outputs: scripts/plot (any output, any format) and scripts/plot_figures.py
(the README's figures) draw through these modules.

  fields.py      the outputs' fields the pictures read (checked against `apogee fields`)
  items.py       what an output holds, one shape per kind whatever the format
  read.py        which output a file holds (read_csv.py, read_json.py: each format's readers)
  spec.py        what the pictures take from the spec: description, limits, motor, gravity
  names.py       the words on the pictures: strategies, spec leaves with their units, values
  style.py       one look for every picture and the deterministic, atomic save (output.py: its
                 format, told by its name)
  overlay.py     several flights or curves in one picture: their names, colours, line styles
  simulate.py    flights against time
  optimize.py    the apogee against one or two swept leaves
  bars.py        outputs of one number a row: simulate --summary, size, optimize without a sweep
  dispersion.py  histograms of the apogee with the percentiles
  curve.py       the apogee against phi (the paper's Figs. 2 and 4)
  cli.py         scripts/plot's command line (errors.py: the one error a user's input gives)

Only Debian's python3-matplotlib is needed (scripts/setup --with-plots).
"""
