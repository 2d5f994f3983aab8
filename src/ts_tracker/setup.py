from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_tracker'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/config/objects', glob('config/objects/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='Stereo colour tracking, saliency, gaze control and stereo calibration.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'tracker = ts_tracker.tracker_node:main',
            'gaze_controller = ts_tracker.gaze_controller_node:main',
            'ts_calibrate_stereo = ts_tracker.calibrate_cli:main',
            'ts_track = ts_tracker.track_cli:main',
        ],
    },
)
