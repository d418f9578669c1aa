"""The paper's experiments, figures and the results index, as functions the notebooks call."""
