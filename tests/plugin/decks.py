"""Deck fragments shared by the pair-style tests."""

LOAD_STYLES = 'if "$(is_defined(variable,plugin))" then "plugin load ${plugin}"\n'

HEADER_2D = LOAD_STYLES + """\
dimension 2
units lj
atom_style sphere
boundary p p p
comm_modify vel yes
newton ${newton}
"""

FORCE_DUMP = ("write_dump all custom forces.dump id x y vx vy omegaz fx fy tqz "
              "modify format float %.17g sort id\n")
