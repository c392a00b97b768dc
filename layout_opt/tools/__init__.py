"""Developer tools that regenerate committed files from real output (not part of the command line).

* :mod:`layout_opt.tools.refresh_exports`: the exports beside every committed layout file;
* :mod:`layout_opt.tools.readme_samples`: the README's sample outputs.
"""
