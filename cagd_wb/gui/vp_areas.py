"""View provider of ``CAGD::RegionProperties`` (issue 17): Part draws the centroid marker (a vertex and a
cross in the region's plane), large and red; double-click opens the panel with the figures beside OCC's."""
from cagd_wb.gui.viewproviders import ViewProviderBase

CENTROID_RGB = (0.8, 0.0, 0.0)


class ViewProviderRegion(ViewProviderBase):
    PANEL = "cagd_wb.gui.taskpanels.areas:RegionPanel"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.LineColor = CENTROID_RGB
        vobj.LineWidth = 2.0
        vobj.PointColor = CENTROID_RGB
        vobj.PointSize = 8.0
