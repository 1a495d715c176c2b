# A low-adhesion event (LOW or VERY_LOW) along the route. An event is published when it opens,
# on every update, and once when it closes.
# header.stamp: time of the update; header.frame_id: "map".

uint8 DRY=0
uint8 WET=1
uint8 LOW=2
uint8 VERY_LOW=3
uint8 UNKNOWN=255

uint8 OPEN=0
uint8 UPDATE=1
uint8 CLOSED=2

std_msgs/Header header
uint32 event_id                 # unique per run, increasing from 1
uint8 status                    # OPEN, UPDATE or CLOSED
uint8 condition                 # worst condition seen in the event (LOW or VERY_LOW)
float64 start_chainage_m        # chainage where the event starts [m]
float64 end_chainage_m          # chainage where it ends [m]. OPEN and UPDATE: the end of the last
                                # low window seen so far (the evidence end); CLOSED: the localised
                                # end, where inside that window adhesion recovers, which may lie a
                                # few metres before the last UPDATE's value (docs/detection.md)
float64 latitude_deg            # WGS84 latitude of the start; NaN without a geographic origin [deg]
float64 longitude_deg           # WGS84 longitude of the start; NaN without a geographic origin [deg]
float64 end_latitude_deg        # WGS84 latitude of the end [deg]
float64 end_longitude_deg       # WGS84 longitude of the end [deg]
float64 confidence              # confidence in the condition [-], 0..1
float64 min_slope_ratio         # smallest finite fitted creep-slope ratio of the event's windows [-];
                                # NaN when none of them had a fitted slope: a slope is fitted only
                                # where the creepage excitation suffices, so most events (short
                                # ones, on straight track) carry NaN. Not used to classify; the
                                # condition and confidence come from the probabilities
