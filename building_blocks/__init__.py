"""The knowledge base: reusable building-block instances (YAML, compiled into the ontology).

Each ``*.yaml`` file holds instances of the classes in ``ontology/classes.yaml``, grouped by
domain: ``hri.yaml`` (dialog acts), ``behaviour.yaml`` (what people do on their own),
``navigation.yaml`` (drives and regions), ``manipulation.yaml`` (fetch, deliver, objects),
``perception.yaml`` (observation models), ``peers.yaml`` (interaction partners). Every
instance says in ``source`` where its numbers come from: seed 002 where it gives them,
otherwise an explicit assumption. ``data/`` holds tables instances refer to (confusion
tables). After editing, regenerate the ontology: ``python -m ontology.build``.

Examples
--------
>>> sorted(p.name for p in BLOCK_FILES)[:2]
['behaviour.yaml', 'hri.yaml']
"""

from pathlib import Path

BLOCKS_DIR = Path(__file__).resolve().parent
#: The instance files, in the order the knowledge base reads them.
BLOCK_FILES = sorted(BLOCKS_DIR.glob("*.yaml"))
#: Tables that instances refer to by a path relative to this folder.
DATA_DIR = BLOCKS_DIR / "data"
