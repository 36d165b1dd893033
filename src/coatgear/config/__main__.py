"""python -m coatgear.config > config/README.md"""

from .reference import reference_markdown

print(reference_markdown(), end="")
