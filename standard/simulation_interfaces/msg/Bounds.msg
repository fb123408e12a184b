# A volume: none, a box (two corners), a convex hull (3 or more points) or a sphere (centre,
# then a point whose x is the radius).

uint8 TYPE_EMPTY = 0
uint8 TYPE_BOX = 1
uint8 TYPE_CONVEX_HULL = 2
uint8 TYPE_SPHERE = 3

uint8 type
geometry_msgs/Vector3[] points
