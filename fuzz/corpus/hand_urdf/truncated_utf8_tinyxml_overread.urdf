<?xml öersion=¢1.0"?>
<robot name="shapes">file://TTTTdynaTTGT^,/Te?r Tupper="TTTTTTTTTT¬T<link name="lupddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddeddddddddddddddddddddddddddddddddddddddddddduuuuuuuuuuuuuuuuuuuuuuuuuuuu>(ä
