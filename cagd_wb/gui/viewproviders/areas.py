"""View provider of ``CAGD::RegionProperties`` (issue 17): Part draws the centroid marker (a vertex and a
cross in the region's plane), large and red; double-click opens the panel with the figures beside OCC's."""
from cagd_wb.gui.viewproviders.base import ViewProviderBase

CENTROID_RGB = (0.8, 0.0, 0.0)


class ViewProviderRegion(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.areas:RegionPanel"
    DEFAULTS = {"LineColor": CENTROID_RGB, "LineWidth": 2.0, "PointColor": CENTROID_RGB, "PointSize": 8.0}
